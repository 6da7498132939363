//! Unix seconds to a UTC calendar date, without a date crate (we need only this direction).

/// A UTC date and time, to the second.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UtcDateTime {
    pub year: u16,
    pub month: u8,
    pub day: u8,
    pub hour: u8,
    pub minute: u8,
    pub second: u8,
}

/// 9999-12-31T23:59:59Z: the last instant with a four-digit year.
pub const MAX_UNIX_SECONDS: u64 = 253_402_300_799;

impl UtcDateTime {
    /// The calendar form of `secs` since 1970-01-01T00:00:00Z (no leap seconds, as in Unix
    /// time); `None` after [`MAX_UNIX_SECONDS`].
    pub fn from_unix(secs: u64) -> Option<UtcDateTime> {
        if secs > MAX_UNIX_SECONDS {
            return None;
        }
        let days = (secs / 86_400) as i64;
        let rem = secs % 86_400;
        let (year, month, day) = civil_from_days(days);
        Some(UtcDateTime {
            year: year as u16,
            month,
            day,
            hour: (rem / 3600) as u8,
            minute: (rem / 60 % 60) as u8,
            second: (rem % 60) as u8,
        })
    }

    /// `YYYY-MM-DDThh:mm:ssZ`, a valid xs:dateTime.
    pub fn xs_date_time(&self) -> String {
        format!(
            "{:04}-{:02}-{:02}T{:02}:{:02}:{:02}Z",
            self.year, self.month, self.day, self.hour, self.minute, self.second
        )
    }
}

/// Days since 1970-01-01 to (year, month, day) in the proleptic Gregorian calendar
/// (H. Hinnant's `civil_from_days`, restricted to days >= 0).
fn civil_from_days(days: i64) -> (i64, u8, u8) {
    let z = days + 719_468;
    let era = z / 146_097;
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = (doy - (153 * mp + 2) / 5 + 1) as u8;
    let month = if mp < 10 { mp + 3 } else { mp - 9 } as u8;
    let year = yoe + era * 400 + i64::from(month <= 2);
    (year, month, day)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_instants() {
        let s = |t| UtcDateTime::from_unix(t).map(|d| d.xs_date_time());
        assert_eq!(s(0).as_deref(), Some("1970-01-01T00:00:00Z"));
        assert_eq!(s(951_782_400).as_deref(), Some("2000-02-29T00:00:00Z"));
        assert_eq!(s(1_704_067_199).as_deref(), Some("2023-12-31T23:59:59Z"));
        assert_eq!(s(MAX_UNIX_SECONDS).as_deref(), Some("9999-12-31T23:59:59Z"));
        assert_eq!(s(MAX_UNIX_SECONDS + 1), None);
    }
}
