//! `mcdem compare` and `mcdem plot` on bad input: values at the ends of f64, grid sizes out of
//! range and non-finite cells stop with one line naming the file, the column or the flag, never
//! with a panic or an abort.

#[macro_use]
mod common;

use common::scratch;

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
