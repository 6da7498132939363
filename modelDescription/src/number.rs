//! Numbers as XML attribute values.

use crate::error::Error;

/// `x` with Rust's shortest round-trip formatting (`0.4`, `273.15`, `1e-7`), which is valid
/// xs:double and reads back to the same bits; NaN and infinities are refused, as xs:double's
/// `NaN`/`INF` would be read by most importers as garbage parameters.
pub fn real(x: f64, what: impl FnOnce() -> String) -> Result<String, Error> {
    if x.is_finite() {
        Ok(format!("{x:?}"))
    } else {
        Err(Error::NonFinite {
            what: what(),
            value: x,
        })
    }
}

pub fn boolean(b: bool) -> &'static str {
    if b { "true" } else { "false" }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_formatting() {
        let f = |x: f64| real(x, String::new).expect("finite");
        assert_eq!(f(0.4), "0.4");
        assert_eq!(f(1.0), "1.0");
        assert_eq!(f(273.15), "273.15");
        assert_eq!(f(1e-7), "1e-7");
        assert_eq!(
            f(0.017453292519943295).parse::<f64>().ok(),
            Some(0.017453292519943295)
        );
        assert!(real(f64::NAN, String::new).is_err());
        assert!(real(f64::NEG_INFINITY, String::new).is_err());
    }
}
