//! The command line as a user runs it: outputs, refusals and error messages.

use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_shoulderlab"))
}

fn tmpdir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("shoulderlab-cli-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).expect("tmp");
    d
}

#[test]
fn pose_json_has_38_elements_and_writes_svg() {
    let dir = tmpdir("pose");
    let svg = dir.join("pose.svg");
    let out = bin()
        .args([
            "pose",
            "--plane",
            "30",
            "--arm-elevation",
            "90",
            "--rotation",
            "0",
            "--elbow",
            "90",
            "--subject",
            "male-mean",
            "--json",
            "--svg",
        ])
        .arg(&svg)
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert_eq!(v["elements"].as_array().map(|a| a.len()), Some(38));
    assert_eq!(v["frames"].as_array().map(|a| a.len()), Some(7));
    let text = std::fs::read_to_string(&svg).expect("svg written");
    assert!(text.starts_with("<svg") && text.contains("Posterior Deltoid"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn out_of_range_posture_and_unknown_subject_are_clear_errors() {
    let out = bin()
        .args(["pose", "--arm-elevation", "200"])
        .output()
        .expect("runs");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("elevation") && err.contains("200"), "{err}");
    let out = bin()
        .args(["pose", "--subject", "giant"])
        .output()
        .expect("runs");
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("male-mean"));
}

#[test]
fn reach_then_torques_and_bad_files() {
    let dir = tmpdir("torques");
    let trc = dir.join("reach.trc");
    let out = bin()
        .args([
            "reach",
            "--azimuth",
            "45",
            "--elevation",
            "35",
            "--distance",
            "85",
            "--load",
            "25%",
            "--subject",
            "female-mean",
            "--out",
        ])
        .arg(&trc)
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // Never overwrites without --force.
    let again = bin()
        .args([
            "reach",
            "--azimuth",
            "45",
            "--elevation",
            "35",
            "--distance",
            "85",
            "--out",
        ])
        .arg(&trc)
        .output()
        .expect("runs");
    assert!(!again.status.success());
    let csv = dir.join("loads.csv");
    let out = bin()
        .arg("torques")
        .arg(&trc)
        .args(["--subject", "female-mean", "--load", "2.4kg", "--csv"])
        .arg(&csv)
        .output()
        .expect("runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("dynamic") && text.contains("static") && text.contains("mean / τS"),
        "{text}"
    );
    let rows = std::fs::read_to_string(&csv).expect("csv");
    assert_eq!(rows.lines().count(), 176);
    // The input is never the output.
    let out = bin()
        .arg("torques")
        .arg(&trc)
        .arg("--csv")
        .arg(&trc)
        .arg("--force")
        .output()
        .expect("runs");
    assert!(!out.status.success());
    // A truncated file: the error names the file.
    let full = std::fs::read_to_string(&trc).expect("trc");
    let bad = dir.join("truncated.trc");
    std::fs::write(&bad, &full[..full.len() / 2]).expect("write");
    let out = bin().arg("torques").arg(&bad).output().expect("runs");
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("truncated.trc"), "{err}");
    // An unreachable target.
    let out = bin()
        .args([
            "reach",
            "--azimuth",
            "0",
            "--elevation",
            "35",
            "--distance",
            "120",
            "--out",
        ])
        .arg(dir.join("x.trc"))
        .output()
        .expect("runs");
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("maximum reach"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--solver` picks the muscle force solver; both give the same hold-window forces, and an
/// unknown name is a clear error.
#[test]
fn run_with_either_solver_and_a_bad_solver_name() {
    let run = |solver: &str| {
        bin()
            .args([
                "run",
                "--azimuth",
                "0",
                "--elevation",
                "35",
                "--distance",
                "85",
                "--load",
                "25%",
                "--solver",
                solver,
            ])
            .output()
            .expect("runs")
    };
    let summary = |out: &std::process::Output| -> Vec<String> {
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        // Everything but the first line, which has the time taken.
        String::from_utf8_lossy(&out.stdout)
            .lines()
            .skip(1)
            .map(str::to_string)
            .collect()
    };
    let fast = summary(&run("fast"));
    let clarabel = summary(&run("clarabel"));
    assert!(fast.iter().any(|l| l.contains("nMFP")), "{fast:?}");
    assert_eq!(fast, clarabel);
    let bad = run("simplex");
    assert!(!bad.status.success());
    let err = String::from_utf8_lossy(&bad.stderr);
    assert!(
        err.contains("simplex") && err.contains("fast or clarabel"),
        "{err}"
    );
}

/// Issue 32: a scenario file is a run (`run task.toml`), flags override it, the summary JSON's
/// `scenario` is the file's document and its `command` repeats the same run; a bad file is
/// refused by file, key and range; the default load is the default scenario's 25 % of
/// strength everywhere, and `--help` says so.
#[test]
fn a_scenario_file_runs_and_its_summary_repeats_it() {
    let dir = tmpdir("scenario");
    let task = dir.join("task.toml");
    std::fs::write(
        &task,
        "version = 1\nload = \"1.5kg\"\ntheta = 0.8\n\n[subject]\nname = \"male-mean\"\nmass_kg = 84.6\nstature_m = 1.75\n\n[target]\nazimuth_deg = 30\nelevation_deg = 20\ndistance_pct = 80\n",
    )
    .expect("write");
    let out_a = dir.join("a");
    let out = bin()
        .arg("run")
        .arg(&task)
        .arg("--out")
        .arg(&out_a)
        .output()
        .expect("runs");
    assert!(
        out.status.code() == Some(0) || out.status.code() == Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_a.join("summary.json")).expect("json"))
            .expect("parses");
    assert_eq!(summary["schema"], 3);
    let sc = &summary["scenario"];
    assert_eq!(sc["version"], 1);
    assert_eq!(sc["load"], "1.5kg");
    assert_eq!(sc["theta"], 0.8);
    assert_eq!(sc["subject"]["mass_kg"], 84.6);
    assert_eq!(sc["subject"]["stature_m"], 1.75);
    assert_eq!(sc["target"]["azimuth_deg"], 30.0);
    let command = summary["command"].as_str().expect("a command line");
    assert!(
        command.starts_with("shoulderlab run --azimuth 30 --elevation 20 --distance 80 --subject male-mean --stature 1.75 --mass 84.6 --load 1.5kg"),
        "{command}"
    );
    // The command line gives the same scenario and the same numbers.
    let out_b = dir.join("b");
    let words: Vec<&str> = command.split(' ').skip(1).collect();
    let out = bin()
        .args(&words)
        .arg("--out")
        .arg(&out_b)
        .output()
        .expect("runs");
    assert!(
        out.status.code() != Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let again: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_b.join("summary.json")).expect("json"))
            .expect("parses");
    assert_eq!(again["scenario"], summary["scenario"]);
    assert_eq!(again["summary"], summary["summary"]);
    // The summary's scenario block is a scenario file (JSON form).
    let as_file = dir.join("from-summary.json");
    std::fs::write(&as_file, summary["scenario"].to_string()).expect("write");
    let out = bin()
        .args(["run", "--scenario"])
        .arg(&as_file)
        .args(["--theta", "0.6"])
        .arg("--out")
        .arg(dir.join("c"))
        .output()
        .expect("runs");
    assert!(
        out.status.code() != Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let c: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("c").join("summary.json")).expect("json"),
    )
    .expect("parses");
    assert_eq!(c["scenario"]["theta"], 0.6, "the flag overrides the file");
    assert_eq!(c["scenario"]["load"], "1.5kg");

    // Bad files: the file, the key and the range.
    for (text, want) in [
        ("speed = 3\n", "speed"),
        ("version = 9\n", "version"),
        ("[target]\nazimuth_deg = 200\n", "target.azimuth_deg"),
        ("theta = 1.5\n", "above 0 to 1"),
    ] {
        let bad = dir.join("bad.toml");
        std::fs::write(&bad, text).expect("write");
        let out = bin().arg("run").arg(&bad).output().expect("runs");
        assert_eq!(out.status.code(), Some(2), "{text}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("bad.toml") && err.contains(want),
            "{text}: {err}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `study --shard K/N` for every K, then `study merge`, gives the unsharded table byte for
/// byte; merging refuses a missing shard, a shard twice, another study's part, a table that is
/// not a part, K ≥ N, and never writes over a part.
#[test]
fn sharded_study_merges_into_the_unsharded_table_byte_for_byte() {
    let dir = tmpdir("shard");
    let study = |extra: &[&str], out: &std::path::Path| {
        let o = bin()
            .args(["study", "--thetas", "1,0.7", "--force", "--out"])
            .arg(out)
            .args(extra)
            .output()
            .expect("runs");
        // 1: finished, with frames not solved (ϑ = 0.7 leaves some).
        assert!(
            matches!(o.status.code(), Some(0 | 1)),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
    };
    let whole = dir.join("whole.csv");
    study(&[], &whole);
    let parts: Vec<std::path::PathBuf> = (0..3)
        .map(|k| {
            let p = dir.join(format!("part{k}.csv"));
            study(&["--shard", &format!("{k}/3")], &p);
            p
        })
        .collect();
    let first = std::fs::read_to_string(&parts[0]).expect("part");
    assert!(
        first.starts_with(
            "# shoulderlab study part: shard 0/3 of 156 conditions; grid=dissertation; \
             subjects=male-mean; theta=1,0.7; hand_force=0,0,0; solver=fast\n"
        ),
        "{}",
        first.lines().next().unwrap_or_default()
    );
    assert_eq!(first.lines().count(), 2 + 52);
    let merge = |parts: &[&std::path::PathBuf], out: &std::path::Path| {
        bin()
            .args(["study", "merge"])
            .args(parts)
            .arg("--out")
            .arg(out)
            .arg("--force")
            .output()
            .expect("runs")
    };
    let merged = dir.join("merged.csv");
    // In any order.
    let o = merge(&[&parts[2], &parts[0], &parts[1]], &merged);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        std::fs::read(&merged).expect("merged"),
        std::fs::read(&whole).expect("whole"),
        "the merged table is the unsharded one"
    );
    let err = |o: std::process::Output| {
        assert_eq!(o.status.code(), Some(2));
        String::from_utf8_lossy(&o.stderr).to_string()
    };
    let e = err(merge(&[&parts[0], &parts[2]], &merged));
    assert!(e.contains("shards 1 of 3 are missing"), "{e}");
    let e = err(merge(&[&parts[0], &parts[1], &parts[1]], &merged));
    assert!(e.contains("are both shard 1/3"), "{e}");
    let e = err(merge(&[&parts[0], &parts[1], &whole], &merged));
    assert!(e.contains("whole.csv: not a shard's table"), "{e}");
    let e = err(merge(&[&parts[0], &parts[1], &parts[2]], &parts[1]));
    assert!(e.contains("is an input"), "{e}");
    // A shard of another study (a hand force on every trial).
    let other = dir.join("other.csv");
    study(&["--shard", "1/3", "--hand-force=0,0,-1"], &other);
    let e = err(merge(&[&parts[0], &other, &parts[2]], &merged));
    assert!(
        e.contains("another study") && e.contains("hand_force=0,0,-1"),
        "{e}"
    );
    // A part cut short.
    let short = dir.join("short.csv");
    let text = std::fs::read_to_string(&parts[1]).expect("part");
    let cut: Vec<&str> = text.lines().take(10).collect();
    std::fs::write(&short, cut.join("\n") + "\n").expect("write");
    let e = err(merge(&[&parts[0], &short, &parts[2]], &merged));
    assert!(e.contains("has 52 rows, the file 8"), "{e}");
    for bad in ["3/3", "1/0", "one/3"] {
        let o = bin()
            .args(["study", "--out", "-", "--shard", bad])
            .output()
            .expect("runs");
        let e = err(o);
        assert!(e.contains(&format!("shard {bad}")), "{bad}: {e}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn every_command_defaults_to_the_default_scenarios_load_and_says_so() {
    for cmd in [
        "run", "pose", "torques", "envelope", "render", "summary", "reach",
    ] {
        let out = bin().args([cmd, "--help"]).output().expect("runs");
        if !out.status.success() {
            // `render` is not built without the gui feature.
            assert_eq!(cmd, "render");
            continue;
        }
        let help = String::from_utf8_lossy(&out.stdout);
        assert!(help.contains("[default: 25%]"), "{cmd}: {help}");
        assert!(help.contains("[default: male-mean]"), "{cmd}: {help}");
        assert!(help.contains("--mass"), "{cmd}: {help}");
    }
    // `run` without --load solves 25 % of the mean male's strength, as `summary` does.
    let run = bin().arg("run").output().expect("runs");
    let summary = bin().arg("summary").output().expect("runs");
    let load_line = |o: &std::process::Output| {
        String::from_utf8_lossy(&o.stdout)
            .lines()
            .next()
            .and_then(|l| l.split("; load ").nth(1).map(str::to_string))
    };
    assert_eq!(load_line(&run), load_line(&summary));
    assert_eq!(load_line(&run).as_deref(), Some("1.649 kg"));
}

#[test]
fn the_subjects_own_measures_are_taken_over_a_preset_or_alone() {
    let pose = |args: &[&str]| {
        let out = bin()
            .args(["pose", "--json"])
            .args(args)
            .output()
            .expect("runs");
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let (code, preset, err) = pose(&[]);
    assert!(code != Some(2), "{err}");
    let (code, heavier, err) = pose(&["--mass", "84.6", "--strength", "60"]);
    assert!(code != Some(2), "{err}");
    assert_ne!(preset, heavier, "the measures change the hold");
    let (code, _, err) = pose(&["--subject", "P08", "--mass", "84.6"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("P08") && err.contains("--stature"), "{err}");
    let (code, _, err) = pose(&[
        "--subject",
        "P08",
        "--sex",
        "female",
        "--stature",
        "1.65",
        "--mass",
        "84.6",
        "--strength",
        "35",
    ]);
    assert!(code != Some(2), "{err}");
    let (code, _, err) = pose(&["--stature", "17.5"]);
    assert_eq!(code, Some(2));
    assert!(
        err.contains("--stature 17.5") && err.contains("1 to 2.5 m"),
        "{err}"
    );
    // The arm's elevation is --arm-elevation; --elevation alone is the target's, refused here.
    let (code, _, err) = pose(&["--elevation", "90"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("--arm-elevation"), "{err}");
}

/// `study --population N --seed S`: the sampled subjects' measures in the table, the same
/// sample in every shard (the shards merge into the unsharded table), another seed another
/// sample.
#[test]
fn a_population_study_is_the_same_in_every_shard() {
    let dir = tmpdir("population");
    let study = |extra: &[&str], out: &std::path::Path| {
        let o = bin()
            .args(["study", "--population", "2", "--force", "--out"])
            .arg(out)
            .args(extra)
            .output()
            .expect("runs");
        assert!(
            matches!(o.status.code(), Some(0 | 1)),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
    };
    let whole = dir.join("whole.csv");
    study(&["--seed", "7"], &whole);
    let parts: Vec<std::path::PathBuf> = (0..2)
        .map(|k| {
            let p = dir.join(format!("part{k}.csv"));
            study(&["--seed", "7", "--shard", &format!("{k}/2")], &p);
            p
        })
        .collect();
    let first = std::fs::read_to_string(&parts[0]).expect("part");
    assert!(first.lines().next().unwrap_or_default().contains(
        "subjects=population 2 (NHANES 2021-2023, sex both, seed 7, strength sex-default)"
    ));
    let merged = dir.join("merged.csv");
    let o = bin()
        .args(["study", "merge"])
        .args(&parts)
        .arg("--out")
        .arg(&merged)
        .output()
        .expect("runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&merged).expect("merged");
    assert_eq!(text, std::fs::read_to_string(&whole).expect("whole"));
    // One man and one woman, each with their own measures on all of their 78 rows.
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), 2 * 78);
    assert_eq!((rows[0][0], rows[0][1]), ("male-pop-0", "male"));
    assert_eq!((rows[78][0], rows[78][1]), ("female-pop-0", "female"));
    assert!(rows[..78]
        .iter()
        .all(|r| r[2] == rows[0][2] && r[3] == rows[0][3]));
    let other = dir.join("other.csv");
    study(&["--seed", "8"], &other);
    let other = std::fs::read_to_string(&other).expect("other");
    let other_first: Vec<&str> = other
        .lines()
        .nth(1)
        .unwrap_or_default()
        .split(',')
        .collect();
    assert_ne!(other_first[2], rows[0][2], "another seed, another stature");
    let o = bin()
        .args(["study", "--population", "2", "--out", "-"])
        .output()
        .expect("runs");
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--seed"));
    let _ = std::fs::remove_dir_all(&dir);
}
