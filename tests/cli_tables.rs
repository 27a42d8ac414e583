//! `mcdem compare` and `mcdem plot` on bad input: values at the ends of f64, grid sizes out of
//! range and non-finite cells stop with one line naming the file, the column or the flag, never
//! with a panic or an abort.

#[macro_use]
mod common;

use common::{assert_one_line_failure, scratch};

const LOOP: &str = "strain,stress\n0,0\n0.1,1\n0.2,2\n0.1,1\n0,0\n";

/// A fresh scratch folder `name` holding `good.csv` ([`LOOP`]); the folder and the file.
fn with_good_loop(name: &str) -> (std::path::PathBuf, std::path::PathBuf) {
    let d = scratch("cli-tables", name);
    let good = d.join("good.csv");
    std::fs::write(&good, LOOP).unwrap();
    (d, good)
}

#[test]
fn plot_of_values_at_the_ends_of_f64_does_not_panic() {
    let d = scratch("cli-tables", "extreme");
    // The span of ±1e308 overflows; 10^320 (the axis factor of subnormals) too. Before: a
    // panic (capacity overflow) in the tick positions.
    for (name, rows) in [
        ("huge", "0,1e308\n1,-1e308\n"),
        (
            "max",
            "0,1.7976931348623157e308\n1,-1.7976931348623157e308\n",
        ),
        ("tiny", "0,1e-320\n1e-320,2e-320\n"),
    ] {
        let csv = d.join(format!("{name}.csv"));
        std::fs::write(&csv, format!("strain,stress\n{rows}")).unwrap();
        for ext in ["png", "svg"] {
            let plot = d.join(format!("{name}.{ext}"));
            let out = mcdem_output!("plot", "-o", &plot, "--x", "strain", "--y", "stress", &csv);
            assert!(
                out.status.success(),
                "{name}.{ext}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            assert!(plot.exists(), "{name}.{ext}");
        }
    }
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn compare_points_out_of_range_and_non_finite_cells() {
    let (d, good) = with_good_loop("compare");
    // Before: 0 silently became 2; 1e11 aborted (memory allocation of 800 GB failed).
    for n in ["0", "1", "100000000000"] {
        let out = mcdem_output!("compare", &good, &good, "--points", n);
        assert_one_line_failure(&out, &["--points", n, "allowed 2..=1000000"]);
    }
    // A non-finite cell names its column and data row (before: "non-finite value in row 2").
    let bad = d.join("bad.csv");
    std::fs::write(&bad, "strain,stress\n0,0\n0.1,nan\n0.2,2\n").unwrap();
    let out = mcdem_output!("compare", &good, &bad);
    assert_one_line_failure(
        &out,
        &["bad.csv: column stress, data row 2: NaN is not a finite number"],
    );
    // Too few points on a branch names both files.
    let one = d.join("one.csv");
    std::fs::write(&one, "strain,stress\n0.1,5\n").unwrap();
    let out = mcdem_output!("compare", &good, &one);
    assert_one_line_failure(&out, &["good.csv against", "one.csv", "two points"]);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn plot_at_a_position_that_is_not_finite_is_refused() {
    let (d, good) = with_good_loop("at");
    // Before: "at strain = NaN: good 0" and a plot.
    let plot = d.join("p.png");
    let out = mcdem_output!(
        "plot", "-o", &plot, "--x", "strain", "--y", "stress", "--at", "0.1,nan", &good
    );
    assert_one_line_failure(&out, &["--at NaN", "finite"]);
    assert!(!plot.exists());
    let _ = std::fs::remove_dir_all(&d);
}
