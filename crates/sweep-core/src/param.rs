//! Checks of numeric parameters, shared by the crates whose parameter structs validate
//! themselves: each check names the parameter and says why its value is refused, and
//! each crate's error type takes an [`InvalidParameter`] through `From`.

/// A parameter that is NaN, infinite or out of its range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("invalid {name} = {value}: {reason}")]
pub struct InvalidParameter {
    /// Which parameter.
    pub name: &'static str,
    /// Its value.
    pub value: f64,
    /// Why it is invalid.
    pub reason: &'static str,
}

/// Checks `ok` for a finite `value`, naming it `name`.
///
/// # Errors
///
/// [`InvalidParameter`] with `reason` when `value` is not finite or `ok` is false.
///
/// # Examples
///
/// ```
/// use sweep_core::param::{check, positive};
/// assert!(check("spacing", 0.07, 0.07 < 0.1, "must be under 0.1").is_ok());
/// assert_eq!(positive("speed", -1.0).unwrap_err().reason, "must be positive");
/// ```
pub fn check(
    name: &'static str,
    value: f64,
    ok: bool,
    reason: &'static str,
) -> Result<(), InvalidParameter> {
    if value.is_finite() && ok {
        Ok(())
    } else {
        Err(InvalidParameter {
            name,
            value,
            reason,
        })
    }
}

/// Checks that `value` is finite and positive, naming it `name`.
///
/// # Errors
///
/// [`InvalidParameter`] otherwise.
pub fn positive(name: &'static str, value: f64) -> Result<(), InvalidParameter> {
    check(name, value, value > 0.0, "must be positive")
}

/// Checks that `value` is finite and not negative, naming it `name`.
///
/// # Errors
///
/// [`InvalidParameter`] otherwise.
pub fn non_negative(name: &'static str, value: f64) -> Result<(), InvalidParameter> {
    check(name, value, value >= 0.0, "must be >= 0")
}

/// Checks that `value` is in (0, 1], naming it `name`.
///
/// # Errors
///
/// [`InvalidParameter`] otherwise.
pub fn fraction(name: &'static str, value: f64) -> Result<(), InvalidParameter> {
    check(
        name,
        value,
        value > 0.0 && value <= 1.0,
        "must be in (0, 1]",
    )
}
