//! The verdict file holds no timing: `stiff` (whose S9 and S16 once decided on collisions per
//! CPU second) gives the same `verdicts/ci.ron` bytes when only the runs' timing sidecars
//! change, as they do between any two machines.

mod common;

use common::{grainflow_ok, scratch};
use grainflow::pipeline::Timing;

/// Every `*.timing.ron` sidecar rewritten with CPU seconds 7 times larger and rates 7 times smaller (a machine
/// 7 times slower): the report from the cache writes a byte-identical verdict file, while the
/// sidecars did change (so the test can fail).
#[test]
fn verdict_file_ignores_timing_sidecars() {
    let dir = scratch("verdict-timing");
    let base = ["--profile", "ci", "--results", "res", "--quiet"];
    let report = |out: &str, extra: &[&str]| {
        let mut args = vec!["report", "stiff", "--out", out];
        args.extend(base);
        args.extend(extra);
        grainflow_ok(&dir, &args);
        std::fs::read(dir.join(out).join("verdicts/ci.ron")).unwrap()
    };
    let before = report("a", &[]);
    let mut rewritten = 0;
    for entry in std::fs::read_dir(dir.join("res/runs")).unwrap() {
        let path = entry.unwrap().path();
        if !path.to_string_lossy().ends_with(".timing.ron") {
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap();
        let t: Timing = ron::from_str(&text).unwrap();
        let slower = ron::to_string(&Timing {
            cpu_seconds: t.cpu_seconds * 7.0 + 1.0,
            collisions_per_second: t.collisions_per_second / 7.0 + 1.0,
        })
        .unwrap();
        assert_ne!(slower, text, "{}", path.display());
        std::fs::write(&path, slower).unwrap();
        rewritten += 1;
    }
    assert!(rewritten >= 20, "only {rewritten} timing sidecars");
    let after = report("b", &["--no-compute"]);
    assert!(
        before == after,
        "verdicts/ci.ron changed with the timings:\n{}\n---\n{}",
        String::from_utf8_lossy(&before),
        String::from_utf8_lossy(&after)
    );
}
