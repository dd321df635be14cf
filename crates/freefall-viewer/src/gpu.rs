//! Adapter and device selection, with one clear error when nothing usable is found.

use crate::error::ViewerError;

/// The wgpu objects the viewer renders with.
#[derive(Debug)]
pub struct Gpu {
    /// The wgpu instance (kept to create surfaces).
    pub instance: wgpu::Instance,
    /// The adapter in use.
    pub adapter: wgpu::Adapter,
    /// The logical device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// True when timestamp queries were enabled (GPU frame time in the stats).
    pub timestamps: bool,
}

/// Names of the backends in a set, e.g. `"vulkan, gl"`.
pub fn backend_names(backends: wgpu::Backends) -> String {
    let names: Vec<&str> = [
        (wgpu::Backends::VULKAN, "vulkan"),
        (wgpu::Backends::METAL, "metal"),
        (wgpu::Backends::DX12, "dx12"),
        (wgpu::Backends::GL, "gl"),
        (wgpu::Backends::BROWSER_WEBGPU, "webgpu"),
    ]
    .into_iter()
    .filter(|(b, _)| backends.contains(*b))
    .map(|(_, n)| n)
    .collect();
    if names.is_empty() {
        "none".to_owned()
    } else {
        names.join(", ")
    }
}

/// Where the backend set comes from, for the no-adapter message.
fn backend_origin() -> String {
    match std::env::var("WGPU_BACKEND") {
        Ok(v) => format!("from WGPU_BACKEND={v}"),
        Err(_) => "the platform default; set WGPU_BACKEND to choose".to_owned(),
    }
}

/// A wgpu instance for offscreen rendering: backends from `WGPU_BACKEND` if set.
pub fn headless_instance() -> wgpu::Instance {
    wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env())
}

impl Gpu {
    /// Picks an adapter (compatible with `surface` if given) and creates the device.
    ///
    /// # Errors
    /// [`ViewerError::NoAdapter`] naming the backends tried and the adapters seen, or
    /// [`ViewerError::RequestDevice`].
    pub fn new(
        instance: wgpu::Instance,
        surface: Option<&wgpu::Surface<'_>>,
    ) -> Result<Gpu, ViewerError> {
        let requested = wgpu::Backends::default().with_env();
        let backends = requested & wgpu::Instance::enabled_backend_features();
        let options = wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: surface,
            apply_limit_buckets: false,
        };
        let adapter = pollster::block_on(instance.request_adapter(&options)).map_err(|e| {
            let seen = pollster::block_on(instance.enumerate_adapters(backends));
            let seen = if seen.is_empty() {
                "no adapters found".to_owned()
            } else {
                let names: Vec<String> = seen
                    .iter()
                    .map(|a| {
                        let i = a.get_info();
                        format!("{} ({:?})", i.name, i.backend)
                    })
                    .collect();
                format!("adapters seen but not usable: {}", names.join("; "))
            };
            ViewerError::NoAdapter {
                backends: backend_names(requested),
                source_of_backends: format!(
                    "{}; built with {}",
                    backend_origin(),
                    backend_names(wgpu::Instance::enabled_backend_features())
                ),
                detail: format!("{e}; {seen}").replace('\n', "; "),
            }
        })?;
        let timestamps = adapter.features().contains(wgpu::Features::TIMESTAMP_QUERY);
        let required_features = if timestamps {
            wgpu::Features::TIMESTAMP_QUERY
        } else {
            wgpu::Features::empty()
        };
        let descriptor = wgpu::DeviceDescriptor {
            label: Some("freefall-viewer"),
            required_features,
            required_limits: adapter.limits(),
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        };
        let (device, queue) =
            pollster::block_on(adapter.request_device(&descriptor)).map_err(|source| {
                ViewerError::RequestDevice {
                    adapter: adapter.get_info().name,
                    source,
                }
            })?;
        Ok(Gpu {
            instance,
            adapter,
            device,
            queue,
            timestamps,
        })
    }

    /// One line describing the adapter: name, backend, device type.
    pub fn describe(&self) -> String {
        let i = self.adapter.get_info();
        format!("{} ({:?}, {:?})", i.name, i.backend, i.device_type)
    }

    /// True on a software adapter (`DeviceType::Cpu`, e.g. lavapipe): the viewer then draws
    /// without MSAA and updates the petals on the CPU by default.
    pub fn is_cpu_adapter(&self) -> bool {
        self.adapter.get_info().device_type == wgpu::DeviceType::Cpu
    }

    /// The largest of 4 and 1 samples that the adapter supports (with resolve) for both the
    /// colour format and the depth format; 1 on a CPU adapter, where 4× MSAA quadruples
    /// the cost of every full-screen pass (about half of a lavapipe frame).
    pub fn msaa_samples(&self, color: wgpu::TextureFormat, depth: wgpu::TextureFormat) -> u32 {
        if self.is_cpu_adapter() {
            return 1;
        }
        let c = self.adapter.get_texture_format_features(color);
        let d = self.adapter.get_texture_format_features(depth);
        let resolvable = c
            .flags
            .contains(wgpu::TextureFormatFeatureFlags::MULTISAMPLE_RESOLVE);
        if resolvable && c.flags.sample_count_supported(4) && d.flags.sample_count_supported(4) {
            4
        } else {
            1
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn backend_names_list_every_flag() {
        assert_eq!(
            backend_names(wgpu::Backends::VULKAN | wgpu::Backends::GL),
            "vulkan, gl"
        );
        assert_eq!(backend_names(wgpu::Backends::empty()), "none");
    }
}
