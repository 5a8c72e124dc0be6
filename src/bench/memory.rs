//! The peak resident memory of this process, as the kernel counts it.

/// Peak resident set size (the high-water mark `VmHWM` of
/// `/proc/self/status`) in MiB; None where that file does not exist (not
/// Linux) or holds no such line.
pub fn peak_rss_mib() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    parse_vm_hwm_kib(&status).map(|kib| kib as f64 / 1024.0)
}

/// The `VmHWM:   12345 kB` line of a `/proc/<pid>/status` text, in KiB.
fn parse_vm_hwm_kib(status: &str) -> Option<u64> {
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let mut words = line["VmHWM:".len()..].split_whitespace();
    let value = words.next()?.parse().ok()?;
    (words.next() == Some("kB")).then_some(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_high_water_mark_is_read_in_kib() {
        let status = "Name:\th2hev\nVmPeak:\t  900 kB\nVmHWM:\t   12345 kB\nVmRSS:\t 100 kB\n";
        assert_eq!(parse_vm_hwm_kib(status), Some(12345));
        assert_eq!(parse_vm_hwm_kib("VmRSS: 1 kB\n"), None);
        assert_eq!(parse_vm_hwm_kib("VmHWM: 12 MB\n"), None);
    }

    #[test]
    fn this_process_has_a_peak_above_its_code() {
        if cfg!(target_os = "linux") {
            let mib = peak_rss_mib().expect("/proc/self/status has VmHWM");
            assert!(mib > 1.0 && mib < 65536.0, "{mib} MiB");
        }
    }
}
