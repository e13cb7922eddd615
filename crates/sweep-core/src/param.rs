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

/// Checks the numeric fields of a parameter struct in the order written, each named by
/// its field name, and returns from the enclosing function with the first failure
/// (through `?`, so into any error type that takes an [`InvalidParameter`] by `From`).
///
/// A rule is one of this module's checks — `positive`, `non_negative`, `fraction` — or a
/// bound on another field: `above(other)` (`> other`, "must be above other"),
/// `at_least(other)` (`>= other`, "must be >= other") or `at_most(other)` (`<= other`,
/// "must be <= other"). Each rule is followed by `:` and its fields, and ends with `;`.
/// A field may be of any type `f64: From` takes (`f64`, `f32`, `u16`, …); a check that
/// is none of these is written with [`check`] beside it.
///
/// # Examples
///
/// ```
/// use sweep_core::param::InvalidParameter;
///
/// struct Params { speed: f64, spacing: f64, low: u16, high: u16 }
///
/// impl Params {
///     fn validate(&self) -> Result<(), InvalidParameter> {
///         sweep_core::check_fields!(self;
///             positive: speed;
///             non_negative: spacing;
///             above(low): high;
///         );
///         Ok(())
///     }
/// }
///
/// let ok = Params { speed: 0.3, spacing: 0.0, low: 100, high: 250 };
/// assert!(ok.validate().is_ok());
/// let e = Params { high: 50, ..ok }.validate().unwrap_err();
/// assert_eq!((e.name, e.reason), ("high", "must be above low"));
/// let e = Params { speed: f64::NAN, spacing: -1.0, ..ok }.validate().unwrap_err();
/// assert_eq!(e.name, "speed"); // the first bad one, in the order written
/// ```
#[macro_export]
macro_rules! check_fields {
    ($params:expr; $($rules:tt)*) => {
        let params = &$params;
        $crate::__check_fields!(params; $($rules)*);
    };
}

/// The rules of [`check_fields!`], one at a time.
#[doc(hidden)]
#[macro_export]
macro_rules! __check_fields {
    ($p:ident;) => {};
    ($p:ident; above($other:ident): $($field:ident),+; $($rest:tt)*) => {
        $crate::__check_fields!(@bound $p, >, "must be above ", $other, $($field),+);
        $crate::__check_fields!($p; $($rest)*);
    };
    ($p:ident; at_least($other:ident): $($field:ident),+; $($rest:tt)*) => {
        $crate::__check_fields!(@bound $p, >=, "must be >= ", $other, $($field),+);
        $crate::__check_fields!($p; $($rest)*);
    };
    ($p:ident; at_most($other:ident): $($field:ident),+; $($rest:tt)*) => {
        $crate::__check_fields!(@bound $p, <=, "must be <= ", $other, $($field),+);
        $crate::__check_fields!($p; $($rest)*);
    };
    ($p:ident; $rule:ident: $($field:ident),+; $($rest:tt)*) => {
        $(
            $crate::param::$rule(::core::stringify!($field), f64::from($p.$field))?;
        )+
        $crate::__check_fields!($p; $($rest)*);
    };
    (@bound $p:ident, $op:tt, $reason:literal, $other:ident, $($field:ident),+) => {
        $(
            $crate::param::check(
                ::core::stringify!($field),
                f64::from($p.$field),
                $p.$field $op $p.$other,
                ::core::concat!($reason, ::core::stringify!($other)),
            )?;
        )+
    };
}

/// `Default` (the default parameters), `new` (checked parameters) and `params` for a
/// type `$ty` made from parameters `$params` — a behaviour, a coverage strategy — that
/// has an infallible `fn with(params: $params) -> Self` and a `params` field, and whose
/// parameters check themselves with `fn validate(&self) -> Result<(), $error>`.
///
/// # Examples
///
/// ```
/// use sweep_core::param::{InvalidParameter, positive};
///
/// #[derive(Debug, Clone, Copy, Default)]
/// pub struct CreepParams { pub speed: f64 }
/// impl CreepParams {
///     fn validate(&self) -> Result<(), InvalidParameter> { positive("speed", self.speed) }
/// }
///
/// /// Drives ahead at a creep.
/// pub struct Creep { params: CreepParams }
/// impl Creep {
///     fn with(params: CreepParams) -> Self { Self { params } }
/// }
/// sweep_core::validated_constructors!(Creep, CreepParams, InvalidParameter);
///
/// assert!(Creep::new(CreepParams { speed: 0.1 }).is_ok());
/// assert!(Creep::new(CreepParams { speed: -1.0 }).is_err());
/// assert_eq!(Creep::default().params().speed, 0.0);
/// ```
#[macro_export]
macro_rules! validated_constructors {
    ($ty:ident, $params:ident, $error:ty) => {
        impl Default for $ty {
            fn default() -> Self {
                Self::with($params::default())
            }
        }

        impl $ty {
            #[doc = ::core::concat!("A [`", ::core::stringify!($ty), "`] with `params`.")]
            ///
            /// # Errors
            ///
            #[doc = ::core::concat!("As [`", ::core::stringify!($params), "::validate`].")]
            pub fn new(params: $params) -> Result<Self, $error> {
                params.validate()?;
                Ok(Self::with(params))
            }

            /// The parameters.
            #[must_use]
            pub fn params(&self) -> &$params {
                &self.params
            }
        }
    };
}
