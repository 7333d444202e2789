//! On-CPU time of the benchmarking thread as a criterion measurement.

use cpu_time::ThreadTime;
use criterion::measurement::{Measurement, ValueFormatter, WallTime};
use std::time::Duration;

/// Criterion measurement: on-CPU time of the benchmarking thread
/// (`CLOCK_THREAD_CPUTIME_ID`), so that time spent waiting for a core on the shared,
/// oversubscribed machine is not counted. Formatted like wall time.
pub struct CpuTime {
    pub wall: WallTime,
}

impl Measurement for CpuTime {
    type Intermediate = ThreadTime;
    type Value = Duration;
    fn start(&self) -> ThreadTime {
        ThreadTime::now()
    }
    fn end(&self, i: ThreadTime) -> Duration {
        i.elapsed()
    }
    fn add(&self, a: &Duration, b: &Duration) -> Duration {
        *a + *b
    }
    fn zero(&self) -> Duration {
        Duration::ZERO
    }
    fn to_f64(&self, v: &Duration) -> f64 {
        v.as_nanos() as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        self.wall.formatter()
    }
}
