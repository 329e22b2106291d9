//! Work split across CI jobs: `dxr-run check` over a whole tree (check manifests, `--shard
//! I/N`, JUnit reports, `merge-reports` joining the shards' JSON and SARIF), and renders split
//! with `render --shard I/N` and joined by `merge`, each shard a separate process.

mod common;
use common::{dxr_run, scratch, workspace};

use std::collections::BTreeSet;
use std::path::PathBuf;
use std::process::Command;

fn temp(name: &str) -> PathBuf {
    scratch("dxr-run-check-ci", name)
}

/// The `name` attributes of a JUnit report's test cases.
fn testcases(junit: &str) -> Vec<String> {
    junit
        .lines()
        .filter_map(|l| l.trim().strip_prefix("<testcase name=\""))
        .map(|l| l[..l.find('"').unwrap()].to_string())
        .collect()
}

fn count(dir: &str, suffix: &str) -> usize {
    std::fs::read_dir(workspace().join(dir))
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .ends_with(suffix)
        })
        .count()
}

/// The project's own manifest (its run and IR cases and every sample's run files) checks
/// clean, and says how many files it checked.
#[test]
fn the_project_manifest_checks_clean() {
    let samples = std::fs::read_dir(workspace().join("samples"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .map(|d| d.join("run.toml").is_file() as usize + d.join("dragon.toml").is_file() as usize)
        .sum::<usize>();
    let n = count("hlsl-tests/run", ".hlsl") + count("hlsl-tests/ir", ".hlsl") + samples;
    let (code, _, err) = dxr_run(&["check", "--manifest", "samples/ci/dxr-check.toml"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains(&format!("checked {n} files in ")), "{err}");
    assert!(err.contains(": 0 errors,"), "{err}");
    assert!(err.contains(" 0 files failed"), "{err}");
}

/// `--shard I/N` splits the files into disjoint sets that cover the manifest, for N = 1, 2, 7.
#[test]
fn shards_cover_every_entry_exactly_once() {
    let all = |shard: &str| -> Vec<String> {
        let (code, out, err) = dxr_run(&[
            "check",
            "--manifest",
            "samples/ci/dxr-check.toml",
            "--diagnostics-format",
            "junit",
            "--shard",
            shard,
        ]);
        assert_eq!(code, 0, "{err}");
        testcases(&out)
    };
    let whole = all("1/1");
    assert!(whole.len() > 100, "{}", whole.len());
    let whole_set: BTreeSet<String> = whole.iter().cloned().collect();
    assert_eq!(whole_set.len(), whole.len(), "each file once");
    for n in [2, 7] {
        let mut seen = BTreeSet::new();
        for i in 1..=n {
            let part = all(&format!("{i}/{n}"));
            assert!(!part.is_empty(), "shard {i}/{n} is empty");
            for f in part {
                assert!(seen.insert(f.clone()), "{f} is in two shards of {n}");
            }
        }
        assert_eq!(seen, whole_set, "the shards of {n} cover the manifest");
    }
    let (code, _, err) = dxr_run(&[
        "check",
        "--manifest",
        "samples/ci/dxr-check.toml",
        "--shard",
        "3/2",
    ]);
    assert_eq!(code, 2, "{err}");
}

/// A small tree with errors and warnings: shards' JSON and SARIF reports merged equal the
/// unsharded report; JUnit marks the failing files; options come from the defaults and entries.
#[test]
fn shard_reports_merge_into_the_whole_report() {
    let dir = temp("tree");
    std::fs::create_dir_all(dir.join("inc")).unwrap();
    std::fs::write(
        dir.join("inc/common.hlsli"),
        "float3 tint() { return VALUE; }\n",
    )
    .unwrap();
    let good = "#include \"common.hlsli\"\nRWStructuredBuffer<float3> O;\n[shader(\"raygeneration\")] void RG() { O[0] = tint(); }\n";
    let warn = "RWStructuredBuffer<int> O;\n[shader(\"raygeneration\")] void RG() { float f = 2.5; O[0] = f; }\n";
    let bad = "[shader(\"raygeneration\")] void RG() { undeclared = 1; }\n";
    for i in 0..6 {
        std::fs::write(dir.join(format!("good{i}.hlsl")), good).unwrap();
        std::fs::write(dir.join(format!("warn{i}.hlsl")), warn).unwrap();
    }
    std::fs::write(dir.join("bad.hlsl"), bad).unwrap();
    let manifest = dir.join("dxr-check.toml");
    std::fs::write(
        &manifest,
        "[defaults]\ninclude = [\"inc\"]\n\n[[entry]]\nfiles = [\"good*.hlsl\"]\ndefines = [\"VALUE=float3(1, 2, 3)\"]\n\n[[entry]]\nfiles = [\"*.hlsl\"]\nexclude = [\"good*\"]\ndefines = [\"VALUE=0\"]\n",
    )
    .unwrap();
    let m = manifest.to_str().unwrap();
    let report = |format: &str, shard: Option<&str>| -> (i32, String) {
        let mut args = vec!["check", "--manifest", m, "--diagnostics-format", format];
        if let Some(s) = shard {
            args.extend(["--shard", s]);
        }
        let (code, out, err) = dxr_run(&args);
        assert!(code == 0 || code == 1, "{err}");
        (code, out)
    };
    // The whole tree fails (bad.hlsl) with 6 warnings.
    let (code, whole) = report("json", None);
    assert_eq!(code, 1);
    let whole: serde_json::Value = serde_json::from_str(&whole).unwrap();
    assert_eq!(whole["errors"], 1, "{whole:#}");
    assert_eq!(whole["warnings"], 6, "{whole:#}");
    for format in ["json", "sarif"] {
        let mut parts = Vec::new();
        for i in 1..=3 {
            let (_, out) = report(format, Some(&format!("{i}/3")));
            let p = temp(&format!("part{i}.{format}"));
            std::fs::write(&p, out).unwrap();
            parts.push(p);
        }
        let merged_path = temp(&format!("merged.{format}"));
        let mut args = vec!["merge-reports"];
        args.extend(parts.iter().map(|p| p.to_str().unwrap()));
        args.extend(["-o", merged_path.to_str().unwrap()]);
        let (code, _, err) = dxr_run(&args);
        assert_eq!(code, 0, "{err}");
        let merged: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&merged_path).unwrap()).unwrap();
        let (_, unsharded) = report(format, None);
        let unsharded: serde_json::Value = serde_json::from_str(&unsharded).unwrap();
        let items = |v: &serde_json::Value| -> Vec<String> {
            let list = if format == "json" {
                &v["diagnostics"]
            } else {
                &v["runs"][0]["results"]
            };
            let mut l: Vec<String> = list
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.to_string())
                .collect();
            l.sort();
            l
        };
        assert_eq!(items(&merged), items(&unsharded), "{format}");
        assert_eq!(items(&merged).len(), 7, "{format}");
        if format == "sarif" {
            assert_eq!(
                merged["runs"][0]["tool"]["driver"]["rules"],
                unsharded["runs"][0]["tool"]["driver"]["rules"]
            );
        }
    }
    let (_, junit) = report("junit", None);
    assert_eq!(testcases(&junit).len(), 13, "{junit}");
    assert!(
        junit.contains("tests=\"13\" failures=\"1\" errors=\"0\""),
        "{junit}"
    );
    assert!(
        junit.contains("<failure message=\"1 error, 0 warnings\""),
        "{junit}"
    );
    assert!(junit.contains("cannot find `undeclared`"), "{junit}");
    // Mixing formats is refused.
    let a = temp("part1.json");
    let b = temp("part1.sarif");
    let (code, _, err) = dxr_run(&["merge-reports", a.to_str().unwrap(), b.to_str().unwrap()]);
    assert_eq!(code, 3, "{err}");
}

/// A manifest with an unknown key, or a glob that matches nothing, is an error naming it.
#[test]
fn bad_manifests_are_errors_naming_the_problem() {
    let m = temp("unknown.toml");
    std::fs::write(&m, "[[entry]]\nfiles = [\"*.hlsl\"]\nflavour = 1\n").unwrap();
    let (code, _, err) = dxr_run(&["check", "--manifest", m.to_str().unwrap()]);
    assert_eq!(code, 3, "{err}");
    assert!(err.contains("unknown field `flavour`"), "{err}");
    let m = temp("empty-glob.toml");
    std::fs::write(&m, "[[entry]]\nfiles = [\"nothing-here/*.hlsl\"]\n").unwrap();
    let (code, _, err) = dxr_run(&["check", "--manifest", m.to_str().unwrap()]);
    assert_eq!(code, 3, "{err}");
    assert!(
        err.contains("`nothing-here/*.hlsl` matches no file"),
        "{err}"
    );
}

/// `render --shard I/N` in separate processes (at different thread counts) and `merge`, in any
/// order, give the unsharded render's PNG bytes: a ray-generation launch and a compute launch.
#[test]
fn four_render_shards_merge_into_the_unsharded_image() {
    for (sample, size) in [
        ("samples/procedural", ["--width", "96", "--height", "64"]),
        (
            "samples/inline-shadows",
            ["--set", "dispatch.width=12", "--set", "dispatch.height=8"],
        ),
    ] {
        let name = sample.replace('/', "-");
        let whole = temp(&format!("{name}-whole.png"));
        let mut args = vec!["render", sample];
        args.extend(size);
        args.extend(["-o", whole.to_str().unwrap()]);
        let (code, _, err) = dxr_run(&args);
        assert_eq!(code, 0, "{err}");
        let mut shards = Vec::new();
        for i in 1..=4 {
            let part = temp(&format!("{name}-{i}.dxrs"));
            let shard = format!("{i}/4");
            let threads = if i % 2 == 0 { "1" } else { "2" };
            let mut args = vec!["render", sample];
            args.extend(size);
            args.extend([
                "--shard",
                &shard,
                "--threads",
                threads,
                "-o",
                part.to_str().unwrap(),
            ]);
            let (code, _, err) = dxr_run(&args);
            assert_eq!(code, 0, "{err}");
            assert!(err.contains(&format!("shard {i} of 4: ")), "{err}");
            shards.push(part);
        }
        let merged = temp(&format!("{name}-merged.png"));
        let (code, _, err) = dxr_run(&[
            "merge",
            shards[2].to_str().unwrap(),
            shards[0].to_str().unwrap(),
            shards[3].to_str().unwrap(),
            shards[1].to_str().unwrap(),
            "-o",
            merged.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{err}");
        assert!(
            std::fs::read(&merged).unwrap() == std::fs::read(&whole).unwrap(),
            "{sample}: the merged image differs from the unsharded one"
        );
        // A missing shard and a shard given twice are refused.
        let s: Vec<&str> = shards.iter().map(|p| p.to_str().unwrap()).collect();
        let (code, _, err) = dxr_run(&["merge", s[0], s[1], s[2], "-o", merged.to_str().unwrap()]);
        assert_eq!(code, 3, "{err}");
        assert!(err.contains("shard 4 of 4 is missing"), "{err}");
        let (code, _, err) = dxr_run(&[
            "merge",
            s[0],
            s[1],
            s[2],
            s[2],
            "-o",
            merged.to_str().unwrap(),
        ]);
        assert_eq!(code, 3, "{err}");
        assert!(err.contains("are both shard 3 of 4"), "{err}");
    }
}

/// A shard of another run (a different `--set`) is refused by `merge`; `--shard` needs a
/// `.dxrs` output.
#[test]
fn merge_refuses_shards_of_another_run() {
    let a = temp("run-a.dxrs");
    let b = temp("run-b.dxrs");
    let base = [
        "render",
        "samples/mirror",
        "--width",
        "32",
        "--height",
        "32",
    ];
    let mut args = base.to_vec();
    args.extend(["--shard", "1/2", "-o", a.to_str().unwrap()]);
    assert_eq!(dxr_run(&args).0, 0);
    let mut args = base.to_vec();
    args.extend([
        "--shard",
        "2/2",
        "--set",
        "cbuffer.ambient=0.5",
        "-o",
        b.to_str().unwrap(),
    ]);
    assert_eq!(dxr_run(&args).0, 0);
    let out = temp("run-ab.png");
    let (code, _, err) = dxr_run(&[
        "merge",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 3, "{err}");
    assert!(err.contains("is a shard of another run"), "{err}");
    assert!(!out.exists());
    let mut args = base.to_vec();
    args.extend(["--shard", "1/2", "-o", out.to_str().unwrap()]);
    let (code, _, err) = dxr_run(&args);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("give -o NAME.dxrs"), "{err}");
}

/// The scripts the CI examples (`samples/ci/`: GitHub Actions, Slurm, Kubernetes) run: three
/// `shard.sh` jobs as separate processes, then `merge.sh`, give the unsharded check's SARIF
/// results and the unsharded render.
#[test]
fn the_ci_example_scripts_split_and_merge() {
    let out = temp("ci-example");
    let bin = env!("CARGO_BIN_EXE_dxr-run");
    let run = |args: &[&str]| {
        let o = Command::new("bash")
            .args(args)
            .env("DXR_RUN", bin)
            .current_dir(workspace())
            .output()
            .expect("bash runs");
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    };
    for i in ["1", "2", "3"] {
        run(&["samples/ci/shard.sh", i, "3", out.to_str().unwrap()]);
    }
    run(&["samples/ci/merge.sh", out.to_str().unwrap()]);
    let whole = temp("ci-example-whole.png");
    let (code, _, err) = dxr_run(&["render", "samples/mirror", "-o", whole.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(std::fs::read(out.join("mirror.png")).unwrap() == std::fs::read(&whole).unwrap());
    let merged: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("check.sarif")).unwrap()).unwrap();
    let (_, sarif, _) = dxr_run(&[
        "check",
        "--manifest",
        "samples/ci/dxr-check.toml",
        "--diagnostics-format",
        "sarif",
    ]);
    let sarif: serde_json::Value = serde_json::from_str(&sarif).unwrap();
    let results = |v: &serde_json::Value| v["runs"][0]["results"].as_array().unwrap().len();
    assert_eq!(results(&merged), results(&sarif));
}

/// `import-compile-commands` turns a compile database's DXC commands (as `arguments` and as a
/// quoted `command` with `/T`-style options) into a manifest that checks each file with its own
/// -T -E -I -D, paths relative to the manifest.
#[test]
fn a_compile_database_becomes_a_manifest() {
    let dir = temp("compile-db");
    std::fs::create_dir_all(dir.join("src/inc")).unwrap();
    std::fs::write(
        dir.join("src/inc/value.hlsli"),
        "static const float V = VALUE;\n",
    )
    .unwrap();
    let shader = "#include \"value.hlsli\"\nRWStructuredBuffer<float> O;\n[shader(\"raygeneration\")] void Main() { O[0] = V; }\n";
    std::fs::write(dir.join("src/a.hlsl"), shader).unwrap();
    std::fs::write(dir.join("src/b.hlsl"), shader).unwrap();
    let d = dir.to_str().unwrap();
    let db = format!(
        r#"[
  {{"directory": "{d}/src", "file": "a.hlsl",
    "arguments": ["dxc", "-T", "lib_6_3", "-E", "Main", "-I", "inc", "-D", "VALUE=1.0", "-Fo", "a.dxil", "a.hlsl"]}},
  {{"directory": "{d}/src", "file": "{d}/src/b.hlsl",
    "command": "dxc.exe /T lib_6_5 /E Main -Iinc \"-DVALUE=2.0\" -HV 2021 -Fo b.dxil b.hlsl"}},
  {{"directory": "{d}", "file": "main.cpp", "command": "c++ -c main.cpp"}}
]"#
    );
    let db_path = dir.join("compile_commands.json");
    std::fs::write(&db_path, db).unwrap();
    let manifest = dir.join("dxr-check.toml");
    let (code, _, err) = dxr_run(&[
        "import-compile-commands",
        db_path.to_str().unwrap(),
        "-o",
        manifest.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&manifest).unwrap();
    assert_eq!(text.matches("[[entry]]").count(), 2, "{text}");
    assert!(text.contains("files = [\"src/a.hlsl\"]"), "{text}");
    assert!(text.contains("target = \"lib_6_5\""), "{text}");
    assert!(text.contains("defines = [\"VALUE=2.0\"]"), "{text}");
    assert!(text.contains("include = [\"src/inc\"]"), "{text}");
    let (code, _, err) = dxr_run(&["check", "--manifest", manifest.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("checked 2 files"), "{err}");
    // Without the defines the files do not compile: the options really reach the check.
    let bare = dir.join("bare.toml");
    std::fs::write(
        &bare,
        "[[entry]]\nfiles = [\"src/*.hlsl\"]\ninclude = [\"src/inc\"]\n",
    )
    .unwrap();
    let (code, _, err) = dxr_run(&["check", "--manifest", bare.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
}

/// The JUnit report validates against the JUnit schema that Jenkins' xunit plugin publishes
/// (`junit-10.xsd`, which pytest also validates against), with xmllint, for every kind of test
/// case: passing, passing with warnings, failing (with markup characters in the file name and
/// the diagnostics), and one that could not be checked. `.ci/junit-schema.sh` fetches the
/// schema and `.ci/run` names it in `DXR_JUNIT_XSD`; elsewhere the test skips, saying why,
/// unless `DXR_REQUIRE_JUNIT_XSD` is set.
#[test]
fn junit_reports_validate_against_the_junit_schema() {
    let named = std::env::var_os("DXR_JUNIT_XSD").map(PathBuf::from);
    let xmllint = Command::new("xmllint").arg("--version").output().is_ok();
    let required = std::env::var_os("DXR_REQUIRE_JUNIT_XSD").is_some();
    let Some(xsd) = named.clone().filter(|x| x.is_file() && xmllint) else {
        assert!(
            !required,
            "DXR_REQUIRE_JUNIT_XSD is set, but DXR_JUNIT_XSD ({named:?}) names no file or xmllint is missing (found: {xmllint})"
        );
        println!(
            "skipped: set DXR_JUNIT_XSD to junit-10.xsd and install xmllint \
             (`bash .ci/junit-schema.sh target/junit-schema` does both)"
        );
        return;
    };
    let dir = temp("junit-schema");
    std::fs::create_dir_all(dir.join("folder.hlsl")).unwrap();
    let files = [
        (
            "good.hlsl",
            "RWStructuredBuffer<int> O;\n[shader(\"raygeneration\")] void RG() { O[0] = 1; }\n",
        ),
        (
            "warn.hlsl",
            "RWStructuredBuffer<int> O;\n[shader(\"raygeneration\")] void RG() { float f = 2.5; O[0] = f; }\n",
        ),
        (
            "bad<&'\">.hlsl",
            "[shader(\"raygeneration\")] void RG() { int a = \"<&>\"; }\n",
        ),
    ];
    for (name, text) in files {
        std::fs::write(dir.join(name), text).unwrap();
    }
    std::fs::write(dir.join("bytes.hlsl"), b"\xff\xfe\x01 ]]> \n").unwrap();
    let manifest = dir.join("dxr-check.toml");
    std::fs::write(&manifest, "[[entry]]\nfiles = [\"*.hlsl\"]\n").unwrap();
    let (code, out, err) = dxr_run(&[
        "check",
        "--manifest",
        manifest.to_str().unwrap(),
        "--diagnostics-format",
        "junit",
    ]);
    assert_eq!(code, 3, "{err}");
    assert!(out.contains("<error "), "{out}");
    assert!(out.contains("<failure "), "{out}");
    assert!(out.contains("<system-out>"), "{out}");
    assert_eq!(testcases(&out).len(), 5, "{out}");
    let validate = |xml: &str| -> (bool, String) {
        let p = dir.join("report.xml");
        std::fs::write(&p, xml).unwrap();
        let o = Command::new("xmllint")
            .args(["--noout", "--schema"])
            .arg(&xsd)
            .arg(&p)
            .output()
            .unwrap();
        (
            o.status.success(),
            String::from_utf8_lossy(&o.stderr).into(),
        )
    };
    let (ok, log) = validate(&out);
    assert!(ok, "{log}\n{out}");
    // The validator does reject a report that breaks the schema.
    let (ok, log) = validate(
        &out.replace("<testcase ", "<test-case ")
            .replace("</testcase>", "</test-case>"),
    );
    assert!(!ok, "{log}");
}
