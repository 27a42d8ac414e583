//! Tests of `case.rs`.
use super::*;

const GOOD: &str = r#"
deck = "inputs/decks/compaction.in"
threads = 2
vars = { material = "mcc-a", strain = 0.57, edge = 0.8 }

[[parameter]]
name = "beta"
lower = 0.0
upper = 3.0
start = 1.3

[[parameter]]
name = "escale"
lower = 0.5
upper = 2.0
scale = "log"

[[target]]
kind = "point"
name = "cal"
x = 0.57
value = 29e6
mapping = "strain_current"
y = "sigma_top"

[[target]]
kind = "point"
x = 0.4
value = 10e6
mapping = "strain_die"
fill_density = 0.35
y = "p_mean"
weight = 0.5

[search]
tolerance = 1e-2
jobs = 1
"#;

fn parse(text: &str) -> Result<Case, String> {
    Case::parse(text, Path::new("case.toml"))
}

/// `text` with `from` replaced by `to` is refused, with a message holding every one of `says`.
fn refused(text: &str, from: &str, to: &str, says: &[&str]) {
    let e = parse(&text.replace(from, to)).unwrap_err();
    for s in says {
        assert!(e.contains(s), "{to}: '{s}' is not in {e}");
    }
}

#[test]
fn a_full_case_file() {
    let c = parse(GOOD).unwrap();
    assert_eq!(c.deck, PathBuf::from("inputs/decks/compaction.in"));
    assert_eq!(c.threads, 2);
    assert_eq!(
        c.vars,
        [
            ("edge".to_string(), "0.8".to_string()),
            ("material".into(), "mcc-a".into()),
            ("strain".into(), "0.57".into())
        ]
    );
    assert_eq!(c.out_var, "out");
    assert_eq!(c.parameters.len(), 2);
    assert_eq!(c.parameters[1].scale, Scale::Log);
    assert_eq!(c.targets[0].name, "cal");
    let spaced = parse(&GOOD.replace("name = \"cal\"", "name = \"mcc-a 29 MPa at 0.57\"")).unwrap();
    assert_eq!(spaced.targets[0].name, "mcc-a 29 MPa at 0.57");
    assert_eq!(c.targets[1].name, "target2");
    assert_eq!(c.targets[1].mapping, Mapping::StrainDie);
    assert_eq!(c.targets[1].fill_density, Some(0.35));
    assert_eq!(c.targets[1].y, Quantity::PMean);
    assert_eq!(c.targets[1].weight, 0.5);
    assert_eq!(c.search.tolerance, 1e-2);
    assert_eq!(c.search.r2_target, 0.999);
    assert_eq!(c.search.max_evaluations, 40);
    assert_eq!(c.search.jobs, 1);
    assert!(c.search.sensitivity);
    assert_eq!(c.method(), Method::GaussNewton);
    // Fewer residuals than parameters: Nelder–Mead.
    let one = parse(&GOOD.replace(
        "[[target]]\nkind = \"point\"\nx = 0.4",
        "[[unused]]\nkind = \"point\"\nx = 0.4",
    ));
    assert!(one.is_err());
    let mut c1 = c.clone();
    c1.targets.truncate(1);
    assert_eq!(c1.method(), Method::NelderMead);
}

#[test]
fn unit_coordinates_of_linear_and_log_parameters() {
    let c = parse(GOOD).unwrap();
    let (b, e) = (&c.parameters[0], &c.parameters[1]);
    assert!((b.value(0.5) - 1.5).abs() < 1e-15 && (b.unit(1.5) - 0.5).abs() < 1e-15);
    assert!(
        (e.value(0.5) - 1.0).abs() < 1e-12,
        "log midpoint of [0.5, 2] is 1"
    );
    assert!((e.unit(1.0) - 0.5).abs() < 1e-12);
    // Relative tolerance 1e-3 at β = 1.5 is 1.5e-3 in β, 5e-4 in t; in log scale 1e-3/ln 4.
    assert!((b.unit_tolerance(0.5, 1e-3) - 5e-4).abs() < 1e-15);
    assert!((e.unit_tolerance(0.3, 1e-3) - 1e-3 / 4f64.ln()).abs() < 1e-15);
}

/// Each broken case gives one line naming the file and the key, and what is allowed.
#[test]
fn errors_name_the_file_the_key_and_the_allowed_values() {
    let cases: &[(&str, &str, &[&str])] = &[
        (
            "mapping = \"strain_current\"",
            "mapping = \"strain\"",
            &[
                "case.toml",
                "[[target]] 1 (cal)",
                "mapping",
                "strain_eng, strain_true, strain_current",
            ],
        ),
        (
            "y = \"sigma_top\"",
            "y = \"stress\"",
            &["[[target]] 1", "sigma_top, p_mean"],
        ),
        (
            "upper = 3.0",
            "upper = -1.0",
            &["[[parameter]] 1 (beta)", "lower 0 must be below upper -1"],
        ),
        (
            "start = 1.3",
            "start = 4.0",
            &["start", "4 is not in [0, 3]"],
        ),
        (
            "scale = \"log\"",
            "scale = \"ln\"",
            &["scale", "linear, log"],
        ),
        (
            "lower = 0.5",
            "lower = 0.0",
            &["[[parameter]] 2 (escale)", "needs lower > 0"],
        ),
        (
            "tolerance = 1e-2",
            "tolerance = 0.0",
            &["search.tolerance", "not in (0, 0.5]"],
        ),
        ("jobs = 1", "jobs = 0", &["search.jobs", "1..=256"]),
        (
            "jobs = 1",
            "jobs = 1\nmethod = \"simplex\"",
            &[
                "search.method",
                "auto, root, brent, nelder-mead, gauss-newton",
            ],
        ),
        (
            "jobs = 1",
            "jobs = 1\nmethod = \"brent\"",
            &["'brent' needs one parameter"],
        ),
        (
            "threads = 2",
            "threads = 2\nmaterial = \"mcc-a\"",
            &["case.toml:4", "unknown field `material`"],
        ),
        (
            "fill_density = 0.35",
            "",
            &["[[target]] 2 (target2)", "strain_die needs fill_density"],
        ),
        (
            "kind = \"point\"\nname",
            "kind = \"dot\"\nname",
            &["kind", "point, curve"],
        ),
        ("value = 29e6", "", &["needs x and value"]),
        (
            "value = 29e6",
            "value = 29e6\nfile = \"a.csv\"",
            &["belong to curves"],
        ),
        (
            "name = \"cal\"",
            "name = \"target2\"",
            &["'target2' is used twice"],
        ),
        ("name = \"escale\"", "name = \"beta\"", &["given twice"]),
        (
            "name = \"cal\"",
            "name = \" \"",
            &["name", "non-empty text"],
        ),
    ];
    for (from, to, wanted) in cases {
        assert!(GOOD.contains(from), "{from}");
        let text = GOOD.replacen(from, to, 1);
        let e = parse(&text).expect_err(to);
        assert!(!e.contains('\n'), "one line: {e}");
        for w in *wanted {
            assert!(e.contains(w), "'{w}' missing in: {e}");
        }
    }
    let e = parse("deck = 3").unwrap_err();
    assert!(e.starts_with("case.toml:1:"), "{e}");
    let e = parse("deck = \"d.in\"\n[[target]]\nkind=\"point\"\n").unwrap_err();
    assert!(e.contains("case.toml:2: missing field `mapping`"), "{e}");
    refused(
        GOOD,
        "[[parameter]]",
        "[[unused]]",
        &["unknown field `unused`"],
    );
    let no_parameters = "deck = \"d.in\"\n[[target]]\nkind = \"point\"\nx = 0.5\nvalue = 1e6\nmapping = \"strain_eng\"\ny = \"sigma_top\"\n";
    let e = parse(no_parameters).unwrap_err();
    assert!(e.contains("at least one parameter"), "{e}");
}

/// A case fitting β to one curve target: the table `csv` written as `name` in the scratch folder
/// `tag`, the target's `keys` (columns, branch, factor); the folder and the case text.
fn curve_case(tag: &str, name: &str, csv: &str, keys: &str) -> (std::path::PathBuf, String) {
    let (dir, file) = crate::deck::scratch_file(tag, name, csv);
    let text = format!(
        "deck = \"d.in\"\n[[parameter]]\nname = \"beta\"\nlower = 0\nupper = 3\n[[target]]\nkind = \"curve\"\nfile = \"{}\"\n{keys}mapping = \"strain_current\"\ny = \"sigma_top\"\n",
        file.display()
    );
    (dir, text)
}

/// The curve of the case's first target (a curve target).
fn first_curve(c: &Case) -> &Curve {
    let TargetKind::Curve { curve, .. } = &c.targets[0].kind else {
        panic!("not a curve target")
    };
    curve
}

#[test]
fn curve_targets_read_their_file_branch_factor_range_and_noise() {
    let csv = "eps,s_MPa\n0,0\n0.1,1\n0.2,3\n0.3,6\n0.25,2\n";
    let keys = "x_column = \"eps\"\ny_column = \"s_MPa\"\ny_factor = 1e6\n";
    let (dir, text) = curve_case("case", "target.csv", csv, keys);
    let c = parse(&text).unwrap();
    assert_eq!(c.method(), Method::Brent);
    let curve = first_curve(&c);
    assert_eq!(curve.x, [0.0, 0.1, 0.2, 0.3], "loading branch only");
    assert_eq!(curve.y, [0.0, 1e6, 3e6, 6e6]);
    let c = parse(&text.replace("y_factor", "x_min = 0.05\ny_factor")).unwrap();
    let curve = first_curve(&c);
    assert_eq!(curve.x, [0.1, 0.2, 0.3]);
    let noisy = parse(&text.replace("y_factor", "noise = 0.02\nnoise_seed = 7\ny_factor")).unwrap();
    let n = first_curve(&noisy);
    let f: Vec<f64> = noise_factors(4, 0.02, 7);
    assert_eq!(n.y[3], 6e6 * f[3]);
    assert!(f.iter().all(|v| (v - 1.0).abs() < 0.1) && f.iter().any(|v| *v != 1.0));
    refused(
        &text,
        "\"eps\"",
        "\"strain\"",
        &["no column 'strain'", "columns: eps, s_MPa"],
    );
    let window = |keys: &str, says: &str| {
        refused(&text, "y_factor", &format!("{keys}\ny_factor"), &[says]);
    };
    window("x_min = 0.25", "1 points in the fitted range");
    // A NaN or an empty window is named as such (before: "0 points in the fitted range").
    window("x_max = nan", "x_max: NaN is not a number");
    window(
        "x_min = 0.3\nx_max = 0.1",
        "x_min 0.3 must be below x_max 0.1",
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn seeded_noise_is_standard_normal() {
    let f = noise_factors(20000, 1.0, 3);
    let mean = f.iter().map(|v| v - 1.0).sum::<f64>() / f.len() as f64;
    let var = f.iter().map(|v| (v - 1.0 - mean).powi(2)).sum::<f64>() / f.len() as f64;
    assert!(
        mean.abs() < 0.03 && (var - 1.0).abs() < 0.05,
        "{mean} {var}"
    );
    assert_eq!(noise_factors(5, 0.02, 3), noise_factors(5, 0.02, 3));
    assert_ne!(noise_factors(5, 0.02, 3), noise_factors(5, 0.02, 4));
}

#[test]
fn unloading_branches_and_ensembles() {
    let csv = "eps,s\n0,0\n0.2,3\n0.3,6\n0.28,2\n0.27,0\n";
    let keys = "x_column = \"eps\"\ny_column = \"s\"\nbranch = \"unloading\"\n";
    let (dir, text) = curve_case("case-unl", "full.csv", csv, keys);
    let c = parse(&text).unwrap();
    let curve = first_curve(&c);
    assert_eq!(curve.x, [0.3, 0.28, 0.27], "from the largest x on");
    assert_eq!(c.targets[0].branch, Branch::Unloading);
    assert!(c.ensemble.is_none());
    refused(
        &text,
        "\"unloading\"",
        "\"down\"",
        &["loading, unloading, all"],
    );

    let ens = format!("{text}[ensemble]\nvar = \"mscale\"\nvalues = [1, 1.000000000001]\n");
    let e = parse(&ens).unwrap().ensemble.unwrap();
    assert_eq!((e.var.as_str(), e.values.len()), ("mscale", 2));
    assert_eq!(e.values[1], "1.000000000001");
    refused(
        &ens,
        "\"mscale\"",
        "\"beta\"",
        &["[ensemble]", "also set in [vars] or a [[parameter]]"],
    );
    refused(
        &ens,
        "[1, 1.000000000001]",
        "[1]",
        &["1 member(s): allowed 2 to 50"],
    );
    std::fs::remove_dir_all(&dir).ok();
}
