//! Where and when a result was made: the commit of the code, the machine, the date.
//! The run records, the nightly history and the report take them from here.

/// Commit of the working tree, if this runs inside a git checkout.
pub fn git_commit() -> Option<String> {
    let out = std::process::Command::new("git")
        .args(["rev-parse", "--short=12", "HEAD"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn read_trim(p: &str) -> Option<String> {
    std::fs::read_to_string(p)
        .ok()
        .map(|s| s.trim().to_string())
}

/// `uname -a`-like: kernel name, host, release, version, machine.
pub fn uname() -> String {
    let parts = [
        read_trim("/proc/sys/kernel/ostype").unwrap_or_else(|| std::env::consts::OS.into()),
        read_trim("/proc/sys/kernel/hostname").unwrap_or_default(),
        read_trim("/proc/sys/kernel/osrelease").unwrap_or_default(),
        read_trim("/proc/sys/kernel/version").unwrap_or_default(),
        std::env::consts::ARCH.to_string(),
    ];
    parts
        .iter()
        .filter(|p| !p.is_empty())
        .cloned()
        .collect::<Vec<_>>()
        .join(" ")
}

/// Processor model (from /proc/cpuinfo) and core count.
pub fn cpu() -> String {
    let info = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let model = info
        .lines()
        .find(|l| l.starts_with("model name"))
        .and_then(|l| l.split_once(':'))
        .map(|(_, m)| m.trim().to_string())
        .unwrap_or_else(|| "unknown model".into());
    let listed = info.lines().filter(|l| l.starts_with("processor")).count();
    let available = std::thread::available_parallelism().map_or(0, |n| n.get());
    let cores = if listed > 0 { listed } else { available };
    format!("{model}, {cores} logical cores ({available} available to this process)")
}

/// The current UTC date and time, `YYYY-MM-DD HH:MM:SS UTC`.
pub fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs()) as i64;
    chrono::DateTime::from_timestamp(secs, 0)
        .unwrap_or_default()
        .format("%Y-%m-%d %H:%M:%S UTC")
        .to_string()
}

/// Days from 1970-01-01 to the date `YYYY-MM-DD` (the start of a nightly record's
/// `night`), or `None` if it is not such a date.
pub fn days_since_epoch(date: &str) -> Option<f64> {
    let day = chrono::NaiveDate::parse_from_str(date.get(..10)?, "%Y-%m-%d").ok()?;
    Some(
        day.signed_duration_since(chrono::NaiveDate::default())
            .num_days() as f64,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dates_count_days_from_the_epoch() {
        assert_eq!(days_since_epoch("1970-01-01"), Some(0.0));
        assert_eq!(days_since_epoch("2000-03-01"), Some(11017.0));
        assert_eq!(days_since_epoch("2026-12-18"), Some(20805.0));
        assert_eq!(days_since_epoch("2026-13-01"), None);
        assert_eq!(days_since_epoch("night"), None);
        let now = utc_now();
        assert!(days_since_epoch(&now).unwrap() > 20000.0, "{now}");
    }
}
