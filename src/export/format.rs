//! How numbers are shown to a person (printed summaries, messages) and written as table cells
//! when they may be missing: a failure is never a value.
//!
//! In: an `f64`. Out: text: [`cell`] is the shortest round-trip form of a finite number, or an
//! empty cell for NaN and ±inf (the row's status column says why); [`eng`] and [`quantity`]
//! print with three decimals in the everyday range and in engineering notation (`1.00e306`
//! steps of 10³) outside it, never `-0.000`; [`effort`] prints a Borg CR-10 rating only within
//! the scale.

/// A table cell: the shortest round-trip text of a finite number, empty for NaN or ±inf.
pub fn cell(v: f64) -> String {
    if v.is_finite() {
        v.to_string()
    } else {
        String::new()
    }
}

/// A JSON number, or null for NaN or ±inf.
pub fn json_number(v: f64) -> serde_json::Value {
    serde_json::Number::from_f64(v).map_or(serde_json::Value::Null, serde_json::Value::Number)
}

/// `v` for a person ([`crate::math::eng`]).
pub fn eng(v: f64) -> String {
    crate::math::eng(v)
}

/// `v` and its unit for a person ([`eng`]): `2.400 kg`, `100e306 kg`.
pub fn quantity(v: f64, unit: &str) -> String {
    format!("{} {unit}", eng(v))
}

/// A Borg CR-10 rating within its scale (0–10) with two decimals; outside it, `outside the
/// scale` (the regression extrapolates; the caller warns).
pub fn effort(v: f64) -> String {
    if crate::effort::within_scale(v) {
        format!("{v:.2}")
    } else {
        "outside the scale".to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_for_a_person_are_short_and_never_negative_zero() {
        assert_eq!(eng(1e308), "100e306");
        assert_eq!(eng(-0.0), "0.000");
        assert_eq!(eng(-0.0001), "-100e-6");
        assert_eq!(eng(-0.00001), "-10.0e-6");
        assert_eq!(eng(2.4), "2.400");
        assert_eq!(eng(12345.0), "12.3e3");
        assert_eq!(eng(999_999.0), "1.00e6");
        assert_eq!(eng(f64::NAN), "not a number");
        assert_eq!(quantity(65.945, "kg"), "65.945 kg");
    }

    #[test]
    fn a_missing_number_is_an_empty_cell_and_null() {
        assert_eq!(cell(f64::NAN), "");
        assert_eq!(cell(f64::INFINITY), "");
        assert_eq!(cell(0.5), "0.5");
        assert!(json_number(f64::NAN).is_null());
    }
}
