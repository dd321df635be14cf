//! Set-ups shared by several integration tests.

use freefall::core::glam::Vec3;
use freefall::core::runtime::{
    EmitterArea, EmitterConfig, FieldConfig, MotionLibrary, PetalKindId,
};

/// Two emitters, 3000 slots: a box of petals (slots 0..2000, 800 per second) and a disk of
/// petals and confetti mixed 1 : 3 (slots 2000..3000, 400 per second).
pub fn two_emitters(seed: u64) -> FieldConfig {
    let box_area = EmitterArea::Box {
        min: Vec3::new(-2.0, 2.0, -2.0),
        max: Vec3::new(2.0, 6.0, 2.0),
    };
    let disk = EmitterArea::Disk {
        center: Vec3::new(5.0, 4.0, 0.0),
        radius: 1.5,
    };
    let mut mixed = EmitterConfig::new(disk, 400.0, 1000, MotionLibrary::DEMO_PETAL);
    mixed.mix = vec![
        (MotionLibrary::DEMO_PETAL, 1.0),
        (MotionLibrary::DEMO_CONFETTI, 3.0),
    ];
    FieldConfig::new(
        seed,
        vec![
            EmitterConfig::new(box_area, 800.0, 2000, MotionLibrary::DEMO_PETAL),
            mixed,
        ],
    )
}

/// A kind id that the demo library does not have: the third kind of another library (ids
/// come only from a library, so an unknown one is one from elsewhere).
pub fn kind_unknown_to_the_demo() -> PetalKindId {
    let mut other = MotionLibrary::new(60.0).unwrap();
    let ids: Vec<_> = (0..3)
        .map(|_| other.add_kind("other", 0.01, [1.0; 4]).unwrap())
        .collect();
    assert!(ids[2].index() >= MotionLibrary::demo(1, 0).kinds().len());
    ids[2]
}
