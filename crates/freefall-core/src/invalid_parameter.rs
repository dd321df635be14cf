//! [`InvalidParameter`]: the one shape, and the one message, of "this value is not what
//! that parameter accepts" across the freefall crates.

use std::fmt::Debug;

/// A value a parameter does not accept: its name, the value as it reads back, and what the
/// parameter expects. Every freefall error enum carries it as its `InvalidParameter`
/// variant, so all crates word the refusal alike: `"{name} = {value} is invalid: expected
/// {expected}"`.
///
/// The value is kept as text, so numbers of any type, vectors and names all fit, and a
/// float prints as short as it reads back (`1e30`, not the 31 digits of its f64 widening).
///
/// ```
/// use freefall_core::InvalidParameter;
/// let e = InvalidParameter::new("fps", 1e30f32, "in (0, 1000]");
/// assert_eq!(e.to_string(), "fps = 1e30 is invalid: expected in (0, 1000]");
/// assert_eq!(InvalidParameter::new("count", 0usize, ">= 1").value, "0");
/// ```
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{name} = {value} is invalid: expected {expected}")]
#[non_exhaustive]
pub struct InvalidParameter {
    /// The parameter's name as the caller wrote it (a field, a flag, an argument).
    pub name: &'static str,
    /// The rejected value, as Rust's `Debug` prints it (floats shortest round-trip,
    /// vectors component by component, text quoted).
    pub value: String,
    /// What the parameter accepts, in words.
    pub expected: &'static str,
}

impl InvalidParameter {
    /// `name` refused `value`; it expects `expected`.
    pub fn new(name: &'static str, value: impl Debug, expected: &'static str) -> Self {
        InvalidParameter {
            name,
            value: format!("{value:?}"),
            expected,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_print_as_short_as_they_read_back() {
        let v = |x: &dyn Debug| InvalidParameter::new("x", x, "").value;
        assert_eq!(v(&1e30f32), "1e30");
        assert_eq!(v(&1000.0001f32), "1000.0001");
        assert_eq!(v(&0.1f64), "0.1");
        assert_eq!(v(&f32::NAN), "NaN");
        assert_eq!(v(&f64::NEG_INFINITY), "-inf");
        assert_eq!(v(&4294967296u64), "4294967296");
        assert_eq!(v(&"leaf"), "\"leaf\"");
        assert_eq!(
            v(&glam::Vec3::new(1.0, f32::NAN, 0.5)),
            "Vec3(1.0, NaN, 0.5)"
        );
    }
}
