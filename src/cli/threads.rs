//! One rule for every thread count typed on the command line (`run --threads`, `bench step
//! --threads`, `sweep`/`compare`/`study accuracy --jobs`, each job one solver thread): a whole
//! number from 1 to [`cap`], refused otherwise by clap (exit 2, naming the flag); more than the
//! machine's cores is allowed — a shared node may report fewer than the job will get — but
//! warned about, since threads that take turns on a core make the solver slower, not faster.

/// The most threads a flag may ask for on a machine with fewer cores: a 2D grid of a few
/// hundred thousand cells gains nothing from more, and 65 535 (the old limit) would start
/// that many OS threads.
pub const MAX_THREADS: usize = 256;

/// The machine's logical cores (1 when unknown): the default thread and job count.
pub fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// The largest count accepted: [`MAX_THREADS`], or the cores of a machine that has more (what
/// the default already uses is never refused).
pub fn cap() -> usize {
    MAX_THREADS.max(cores())
}

/// The clap value parser of `--threads N` and `--jobs N`; clap adds the flag and the value to
/// the message.
pub fn parse_count(text: &str) -> Result<usize, String> {
    let cap = cap();
    let range = format!("a whole number of threads from 1 to {cap}");
    match text.trim().parse::<u64>() {
        Ok(0) => Err(format!("expected {range}: 0 threads cannot run anything")),
        Ok(n) if n > cap as u64 => Err(format!(
            "{n} is above the cap of {cap} threads (this machine has {} cores; more threads than cores only slow the solver down)",
            cores()
        )),
        Ok(n) => Ok(n as usize),
        Err(_) => Err(format!("expected {range}")),
    }
}

/// Warns on stderr, once per command (its caller's), when `flag` asked for more threads than
/// the machine has cores.
pub fn warn_oversubscribed(flag: &str, n: usize) {
    let cores = cores();
    if n > cores {
        crate::say_stderr!(
            "warning: {flag} {n}: more than this machine's {cores} core{}; the threads take turns and the solver runs slower, not faster",
            if cores == 1 { "" } else { "s" }
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_from_one_to_the_cap() {
        assert_eq!(parse_count("1"), Ok(1));
        assert_eq!(parse_count(&cap().to_string()), Ok(cap()));
        let zero = parse_count("0").unwrap_err();
        assert!(zero.contains("from 1 to"), "{zero}");
        let above = parse_count(&(cap() + 1).to_string()).unwrap_err();
        assert!(above.contains(&format!("cap of {}", cap())), "{above}");
        for bad in ["-1", "two", "", "1.5", "99999999999999999999999"] {
            assert!(parse_count(bad).is_err(), "{bad}");
        }
    }
}
