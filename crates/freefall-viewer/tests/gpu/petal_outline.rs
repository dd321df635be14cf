//! The drawn outline of one petal seen face-on (`freefall_viewer::scene_renderer`): an
//! ellipse covers π/4 of its bounding box and a rectangle all of it, whichever petal mesh
//! the adapter gets (on a software adapter, the five-vertex bounding rectangle that the
//! petal shader cuts to its inscribed ellipse; elsewhere, the 32-triangle grid).

use freefall_core::glam::{Quat, Vec3};
use freefall_core::runtime::Instance;
use freefall_viewer::camera::OrbitCamera;
use freefall_viewer::gpu::{self, Gpu};
use freefall_viewer::headless;
use freefall_viewer::scene_renderer::{SceneFrame, SceneRenderer};
use freefall_viewer::settings::ShapeKind;
use freefall_viewer::world::WorldMesh;

const SIZE: (u32, u32) = (400, 400);

/// The petal's pixels: where the frame with the petal differs from the frame without it.
/// Returns their count and their bounding box's area in pixels.
fn coverage(gpu: &Gpu, renderer: &mut SceneRenderer, shape: ShapeKind, aspect: f32) -> (u32, u32) {
    // Looking down at the target from 2 m, the petal's normal turned towards the eye: its
    // length runs along the image's x, its width along the image's y.
    let camera = OrbitCamera {
        target: Vec3::new(0.0, 1.5, 0.0),
        distance: 2.0,
        yaw: 0.0,
        pitch: 1.2,
    };
    let petal = Instance {
        position: camera.target.to_array(),
        scale: 0.6,
        rotation: Quat::from_rotation_x(std::f32::consts::FRAC_PI_2 - camera.pitch).to_array(),
        tint: [0.9, 0.3, 0.4, 1.0],
    };
    let world = WorldMesh::default();
    let mut frame = |instances: &[Instance]| {
        let target = headless::offscreen_texture(gpu, SIZE);
        let view = target.create_view(&Default::default());
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        let scene = SceneFrame {
            camera: &camera,
            instances,
            gpu_instances: None,
            lines: &[],
            shape,
            aspect,
            size_exaggeration: 1.0,
            world: (0, &world),
            covered_left: 0,
        };
        renderer.render(gpu, &mut encoder, &view, SIZE, &scene, None);
        gpu.queue.submit([encoder.finish()]);
        headless::read_back(gpu, &target, SIZE).expect("read back")
    };
    let (with, without) = (frame(&[petal]), frame(&[]));
    let (mut count, mut lo, mut hi) = (0, [u32::MAX; 2], [0; 2]);
    for (x, y, p) in with.enumerate_pixels() {
        if p.0 != without.get_pixel(x, y).0 {
            count += 1;
            lo = [lo[0].min(x), lo[1].min(y)];
            hi = [hi[0].max(x), hi[1].max(y)];
        }
    }
    assert!(count > 0, "{shape:?}: the petal is not drawn");
    (count, (hi[0] - lo[0] + 1) * (hi[1] - lo[1] + 1))
}

#[test]
fn a_face_on_petal_covers_its_outline() {
    let gpu = Gpu::new(gpu::headless_instance(), None).expect("adapter");
    let mut renderer = SceneRenderer::new(&gpu, headless::OFFSCREEN_FORMAT);
    for (shape, aspect, fill) in [
        (ShapeKind::Ellipse, 0.6, std::f64::consts::FRAC_PI_4),
        (ShapeKind::Disk, 1.0, std::f64::consts::FRAC_PI_4),
        (ShapeKind::Rectangle, 0.7, 1.0),
    ] {
        let (count, bbox) = coverage(&gpu, &mut renderer, shape, aspect);
        // Some 10⁴ pixels: the edge pixels and the slight perspective and cup change the
        // fraction by about 1 %; an uncut bounding rectangle (1.0 for an ellipse) or the
        // octagon of a 3 × 3 grid (0.71) is far outside.
        let fraction = f64::from(count) / f64::from(bbox);
        println!("{shape:?}: {count} of {bbox} pixels, {fraction:.4}");
        assert!(
            bbox > 10_000,
            "{shape:?}: {bbox} pixels is too small to measure"
        );
        assert!(
            (fraction - fill).abs() < 0.03,
            "{shape:?} on {}: covers {fraction:.3} of its bounding box, expected {fill:.3}",
            gpu.describe()
        );
    }
}
