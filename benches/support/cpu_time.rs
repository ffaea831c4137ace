//! A criterion measurement of the CPU time the process spent (every thread's time on a CPU, from
//! `/proc/self/task/*/schedstat`, Linux), for figures that do not depend on what else the machine runs.
//! A shared machine's wall-clock figures grow with its load; the CPU time of a one-core bench is
//! its time on an idle core, and that of a bench on n threads over n is its wall time on n idle
//! cores (when the work splits evenly).
//!
//! Used by the benches when `SHOULDERLAB_BENCH_CPU` is set ([`main_with`]); their groups then
//! carry the suffix `_cpu`, so that criterion keeps the two kinds of figure apart.

use criterion::measurement::{Measurement, ValueFormatter, WallTime};
use criterion::{Criterion, Throughput};

/// CPU time of the process [ns].
pub struct CpuTime;

fn process_cpu_ns() -> u64 {
    // The sum over the process's threads of the time on a CPU [ns] (the first field of each
    // thread's /proc schedstat; Linux). Rayon's pool threads live as long as the process.
    let tasks = std::fs::read_dir("/proc/self/task").expect("/proc/self/task (Linux only)");
    tasks
        .filter_map(|t| {
            let text = std::fs::read_to_string(t.ok()?.path().join("schedstat")).ok()?;
            text.split_whitespace().next()?.parse::<u64>().ok()
        })
        .sum()
}

/// Formats nanoseconds as criterion's wall time does.
struct Ns;

impl ValueFormatter for Ns {
    fn scale_values(&self, ns: f64, values: &mut [f64]) -> &'static str {
        let (factor, unit) = if ns < 1e3 {
            (1.0, "ns")
        } else if ns < 1e6 {
            (1e-3, "µs")
        } else if ns < 1e9 {
            (1e-6, "ms")
        } else {
            (1e-9, "s")
        };
        values.iter_mut().for_each(|v| *v *= factor);
        unit
    }

    fn scale_throughputs(&self, _typical: f64, t: &Throughput, values: &mut [f64]) -> &'static str {
        let per = match *t {
            Throughput::Elements(n) | Throughput::ElementsAndBytes { elements: n, .. } => n,
            Throughput::Bytes(n) | Throughput::BytesDecimal(n) => n,
            Throughput::Bits(n) => n,
        } as f64;
        values.iter_mut().for_each(|v| *v = per * 1e9 / *v);
        "elem/s (CPU)"
    }

    fn scale_for_machines(&self, _values: &mut [f64]) -> &'static str {
        "ns"
    }
}

impl Measurement for CpuTime {
    type Intermediate = u64;
    type Value = u64;

    fn start(&self) -> u64 {
        process_cpu_ns()
    }
    fn end(&self, i: u64) -> u64 {
        process_cpu_ns().saturating_sub(i)
    }
    fn add(&self, a: &u64, b: &u64) -> u64 {
        a + b
    }
    fn zero(&self) -> u64 {
        0
    }
    fn to_f64(&self, v: &u64) -> f64 {
        *v as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        &Ns
    }
}

/// Run `bench` with criterion's wall clock, or with [`CpuTime`] when `SHOULDERLAB_BENCH_CPU`
/// is set (the group name then ends in `_cpu`).
pub fn main_with(
    wall: impl FnOnce(&mut Criterion<WallTime>, &str),
    cpu: impl FnOnce(&mut Criterion<CpuTime>, &str),
    group: &str,
) {
    if std::env::var_os("SHOULDERLAB_BENCH_CPU").is_some() {
        let mut c = Criterion::default()
            .with_measurement(CpuTime)
            .configure_from_args();
        cpu(&mut c, &format!("{group}_cpu"));
        c.final_summary();
    } else {
        let mut c = Criterion::default().configure_from_args();
        wall(&mut c, group);
        c.final_summary();
    }
}
