//! The FMU's generation time: the commit's, so that the same commit gives the same bytes.

use std::path::Path;
use std::process::Command;

/// A UTC time to the second.
pub struct UtcTime {
    pub year: u16,
    pub month: u8,
    pub day: u8,
    pub hour: u8,
    pub minute: u8,
    pub second: u8,
}

impl UtcTime {
    /// xs:dateTime, as `generationDateAndTime` wants it.
    pub fn xml_date_time(&self) -> String {
        format!(
            "{:04}-{:02}-{:02}T{:02}:{:02}:{:02}Z",
            self.year, self.month, self.day, self.hour, self.minute, self.second
        )
    }

    pub fn zip_date_time(&self) -> Result<zip::DateTime, zip::result::DateTimeRangeError> {
        zip::DateTime::from_date_and_time(
            self.year,
            self.month,
            self.day,
            self.hour,
            self.minute,
            self.second,
        )
    }
}

/// Days since 1970-01-01 to (year, month, day) in the proleptic Gregorian calendar.
fn civil_from_days(days: i64) -> (i64, u8, u8) {
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = (doy - (153 * mp + 2) / 5 + 1) as u8;
    let month = if mp < 10 { mp + 3 } else { mp - 9 } as u8;
    let year = yoe + era * 400 + i64::from(month <= 2);
    (year, month, day)
}

pub fn from_unix_seconds(seconds: i64) -> UtcTime {
    let (days, rest) = (seconds.div_euclid(86_400), seconds.rem_euclid(86_400));
    let (year, month, day) = civil_from_days(days);
    UtcTime {
        // A zip time cannot be before 1980; FMUs are not that old.
        year: year.clamp(1980, 2107) as u16,
        month,
        day,
        hour: (rest / 3600) as u8,
        minute: (rest / 60 % 60) as u8,
        second: (rest % 60) as u8,
    }
}

/// `SOURCE_DATE_EPOCH` if set (the reproducible-builds convention), else the time of the
/// checkout's HEAD commit, else 1980-01-01 (outside git, still reproducible).
pub fn commit_time(root: &Path) -> UtcTime {
    let from_env = std::env::var("SOURCE_DATE_EPOCH")
        .ok()
        .and_then(|s| s.trim().parse::<i64>().ok());
    let from_git = || {
        let output = Command::new("git")
            .current_dir(root)
            .args(["log", "-1", "--format=%ct"])
            .output()
            .ok()?;
        String::from_utf8(output.stdout)
            .ok()?
            .trim()
            .parse::<i64>()
            .ok()
    };
    from_unix_seconds(from_env.or_else(from_git).unwrap_or(315_532_800))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unix_seconds_become_utc_dates() {
        // Before 1980 (zip's epoch) is clamped.
        assert_eq!(from_unix_seconds(0).year, 1980);
        assert_eq!(
            from_unix_seconds(315_532_800).xml_date_time(),
            "1980-01-01T00:00:00Z"
        );
        // 2026-12-13 21:30:00 UTC, checked with `date -u -d @1797197400`.
        assert_eq!(
            from_unix_seconds(1_797_197_400).xml_date_time(),
            "2026-12-13T21:30:00Z"
        );
        // A leap day.
        assert_eq!(
            from_unix_seconds(951_782_400).xml_date_time(),
            "2000-02-29T00:00:00Z"
        );
    }
}
