//! Proves the per-frame update allocates nothing: a counting global allocator
//! counts every allocation made while `PetalField::step` runs after warm-up, on the threads
//! that run it (the rayon pool's workers). Allocations of other threads — the test harness
//! prints "has been running for over 60 seconds" from its own thread on a loaded machine —
//! are not the kernel's and are not counted. The frames include what a game does between
//! steps: bursts of thrown petals, catching the nearest petal, fading one out, a
//! paused frame.
//!
//! Its own test binary, because the global allocator is process-wide.
#![allow(unsafe_code)] // a GlobalAlloc impl is unsafe by definition; it only forwards to System

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicU64, Ordering};

use freefall::core::glam::Vec3;
use freefall::core::glam::{Quat, Vec2};
use freefall::core::runtime::{
    Burst, EmitterArea, EmitterConfig, EmitterId, FieldConfig, MotionLibrary, PetalField, Removal,
    SlotId,
};
use freefall::core::wind::SineGusts;
use freefall::core::world::{Collider, Heightfield};

struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

thread_local! {
    /// Set on the pool's worker threads: only their allocations count.
    static COUNTED: Cell<bool> = const { Cell::new(false) };
}

fn count() {
    // `try_with`: a thread-local being torn down must not panic inside the allocator.
    if COUNTED.try_with(Cell::get).unwrap_or(false) {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
    }
}

// SAFETY: every method forwards to the system allocator unchanged; counting is a relaxed
// atomic increment with no other side effects.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn field(pickup_speed: Option<f32>) -> PetalField {
    let area = EmitterArea::Box {
        min: Vec3::new(-3.0, 0.5, -3.0),
        max: Vec3::new(3.0, 4.0, 3.0),
    };
    let mut cfg = FieldConfig::new(
        17,
        vec![
            EmitterConfig::new(area, 5000.0, 20_000, MotionLibrary::DEMO_PETAL),
            EmitterConfig::new(area, 2000.0, 10_000, MotionLibrary::DEMO_CONFETTI),
        ],
    );
    cfg.rest_duration = 0.3;
    cfg.fade_duration = 0.3;
    cfg.pickup_speed = pickup_speed;
    PetalField::new(cfg, MotionLibrary::demo(16, 5))
        .unwrap()
        .with_wind(SineGusts {
            mean: Vec3::new(4.0, 0.0, 1.0),
            amplitude: 2.0,
            wavelength: 5.0,
        })
}

/// The field on hills, with four colliders (one moved every frame) and pick-up on.
fn world_field() -> PetalField {
    let n = 33;
    let heights: Vec<f32> = (0..n * n)
        .map(|k| 0.2 + 0.2 * ((k % n) as f32 * 0.4).sin() * ((k / n) as f32 * 0.3).cos())
        .collect();
    let hills = Heightfield::new(Vec2::new(-8.0, -8.0), 0.5, n, n, &heights).unwrap();
    // Gusts of 4 ± 2 m/s: resting petals are picked up now and then.
    let mut field = field(Some(4.5)).with_ground(hills).unwrap();
    for c in [
        Collider::cuboid(Vec3::new(-1.0, 0.8, 0.0), Vec3::new(0.8, 0.03, 0.5)),
        Collider::Sphere {
            center: Vec3::new(1.5, 0.9, 0.5),
            radius: 0.5,
        },
        Collider::Capsule {
            a: Vec3::new(-1.0, 0.7, -1.6),
            b: Vec3::new(1.5, 0.7, -1.2),
            radius: 0.25,
        },
        Collider::Cuboid {
            center: Vec3::new(0.0, 1.4, 1.8),
            half_extents: Vec3::new(0.9, 0.05, 0.6),
            rotation: Quat::from_rotation_x(0.3),
        },
    ] {
        field.add_collider(c).unwrap();
    }
    field
}

/// One frame of a game: ragged frame times (including long ones that sub-step and a
/// stall), a burst of thrown petals now and then, the nearest petal caught, one faded, a
/// paused frame.
fn game_frame(field: &mut PetalField, frame: usize) {
    let dt = if frame == 1300 {
        5.0
    } else {
        1.0 / 60.0 + (frame % 7) as f32 * 0.01
    };
    if frame % 50 == 0 {
        let at = Vec3::new(0.0, 3.0, 0.0);
        let burst = Burst::at_point(at, 300).with_velocity(Vec3::new(3.0, 2.0, 0.0));
        field
            .burst(EmitterId::new((frame / 50) % 2), &burst)
            .unwrap();
    }
    let hands = Vec3::new(0.0, 2.0, 0.0);
    if let Some((slot, _)) = field.nearest_airborne(hands, 1.0).unwrap() {
        field.kill(slot, Removal::Immediate).unwrap();
    }
    field
        .kill(SlotId::new(frame * 7 % 30_000), Removal::Fade)
        .unwrap();
    if let Some(&(handle, Collider::Sphere { radius, .. })) = field.colliders().get(1) {
        let center = Vec3::new(1.5 * (frame as f32 * 0.01).cos(), 0.9, 0.5);
        field
            .set_collider(handle, Collider::Sphere { center, radius })
            .unwrap();
    }
    field.step(dt).unwrap();
    if frame % 100 == 0 {
        field.step(0.0).unwrap();
    }
}

/// One test for both fields: the count is process-wide, so two tests running at once would
/// count each other's allocations.
#[test]
fn step_allocates_nothing_after_warm_up() {
    let mut plain = field(None);
    let mut world = world_field();
    allocates_nothing(&mut plain, 2_000);
    // Fewer frames on the hills (the debug build is slow): still thousands of pick-ups,
    // landings on colliders and collider moves.
    allocates_nothing(&mut world, 500);
}

/// Warms `field` up for 300 frames, then counts the allocations of `frames` more.
fn allocates_nothing(field: &mut PetalField, frames: usize) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .start_handler(|_| COUNTED.with(|c| c.set(true)))
        .build()
        .unwrap();
    // Called from inside the pool, as a game's frame loop running on a rayon pool would.
    let (during, spawned_before, spawned_after) = pool.install(|| {
        // Warm-up with the same kind of frames: rayon's thread-locals, the first spawns.
        for frame in 0..300 {
            game_frame(field, frame);
        }
        let spawned_before = field.spawned();
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        for frame in 300..300 + frames {
            game_frame(field, frame);
        }
        let after = ALLOCATIONS.load(Ordering::SeqCst);
        (after - before, spawned_before, field.spawned())
    });
    assert!(
        spawned_after > spawned_before + 5 * frames as u64,
        "the run must recycle slots"
    );
    assert_eq!(during, 0, "{during} allocations during {frames} frames");
}
