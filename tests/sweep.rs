//! `gtvp sweep` end to end: the trials are the product of the spec, the
//! table does not depend on the number of jobs (but for wall and plan
//! times), the Parquet file reads back as written, and the CLI writes the
//! table, the CSV and a heat map per pair of swept parameters.

use std::path::{Path, PathBuf};
use std::process::Command;

use gtvp::sweep::table::results_table;
use gtvp::sweep::{Column, SweepSpec, Table, sweep};

/// The small sweep both test suites run (16 trials).
const SPEC: &str = include_str!("data/small_sweep.toml");

fn spec_in(dir: &Path) -> (PathBuf, SweepSpec) {
    std::fs::create_dir_all(dir).expect("dir");
    let path = dir.join("small.toml");
    std::fs::write(&path, SPEC).expect("write spec");
    let spec = SweepSpec::load(&path).expect("valid spec");
    (path, spec)
}

fn scratch(name: &str) -> PathBuf {
    Path::new(env!("CARGO_TARGET_TMPDIR")).join(name)
}

#[test]
fn the_table_is_the_product_and_the_same_for_one_and_two_jobs() {
    let (_, spec) = spec_in(&scratch("sweep_jobs"));
    let one = sweep(&spec, 1, &|_| {}).expect("sweep");
    let two = sweep(&spec, 2, &|_| {}).expect("sweep");
    assert_eq!(one.len(), 2 * 2 * 2 * 2);
    let (t1, t2) = (
        results_table(&one, spec.units),
        results_table(&two, spec.units),
    );
    assert_eq!(t1.deterministic(), t2.deterministic());
    assert!(t1.deterministic().column("wall_seconds").is_none());
    // Every trial ran (no error) and measured a clearance, in millimetres.
    let Some(Column::Text(errors)) = t1.column("error") else {
        panic!("error column")
    };
    assert!(errors.iter().all(Option::is_none), "{errors:?}");
    let Some(Column::Number(clearance)) = t1.column("min_clearance_mm") else {
        panic!("clearance column")
    };
    assert!(
        clearance
            .iter()
            .all(|c| c.is_some_and(|c| c > 1.0 && c < 2000.0))
    );
    // The swept values are the ones the rows ran with.
    let Some(Column::Number(order)) = t1.column("order") else {
        panic!("order column")
    };
    assert_eq!(
        &order[..4],
        &[Some(3.0), Some(5.0), Some(3.0), Some(5.0)][..]
    );
    // A faster variant is a different run.
    let Some(Column::Number(speed)) = t1.column("speed_scale") else {
        panic!("speed column")
    };
    assert_eq!(speed[0], Some(1.0));
    assert_eq!(speed[4], Some(2.0));
}

fn read_parquet(path: &Path) -> arrow_array::RecordBatch {
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    let file = std::fs::File::open(path).expect("parquet file");
    let mut reader = ParquetRecordBatchReaderBuilder::try_new(file)
        .expect("parquet")
        .build()
        .expect("reader");
    reader.next().expect("one batch").expect("batch")
}

#[test]
fn the_cli_writes_parquet_csv_and_heat_maps() {
    let dir = scratch("sweep_cli");
    let (path, spec) = spec_in(&dir);
    let out = dir.join("out/small.parquet");
    let run = Command::new(env!("CARGO_BIN_EXE_gtvp"))
        .args([
            "sweep",
            &path.display().to_string(),
            "--quiet",
            "--jobs",
            "2",
            "--out",
        ])
        .arg(&out)
        .output()
        .expect("gtvp runs");
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(
        run.status.success(),
        "{stdout}{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(stdout.contains("16 trials"), "{stdout}");
    // One line per point of the swept values: scale x order x speed.
    assert_eq!(
        stdout.lines().filter(|l| l.starts_with("| 1.")).count(),
        8,
        "{stdout}"
    );

    let batch = read_parquet(&out);
    assert_eq!(batch.num_rows(), 16);
    let table: Table = results_table(&sweep(&spec, 2, &|_| {}).expect("sweep"), spec.units);
    assert_eq!(batch.num_columns(), table.columns.len());
    let ids = batch
        .column_by_name("trial_id")
        .expect("trial_id")
        .as_any()
        .downcast_ref::<arrow_array::StringArray>()
        .expect("text");
    let Some(Column::Text(expected)) = table.column("trial_id") else {
        panic!("ids")
    };
    for (i, id) in expected.iter().enumerate() {
        assert_eq!(Some(ids.value(i)), id.as_deref());
    }
    let csv = std::fs::read_to_string(out.with_extension("csv")).expect("csv");
    assert_eq!(csv.lines().count(), 17);
    assert!(csv.starts_with("trial_id,scene,"));
    // Three swept axes (scale, order, speed_scale): three pairs.
    for pair in ["scale_order", "scale_speed_scale", "order_speed_scale"] {
        let svg = dir.join(format!("out/small_{pair}.svg"));
        let text = std::fs::read_to_string(&svg).unwrap_or_else(|_| panic!("{}", svg.display()));
        assert!(text.contains("failure rate (16 trials)"), "{pair}");
    }
}

/// `gtvp sweep SPEC` refusing the spec: exit 1, and its message.
fn refused(spec: &Path) -> String {
    let run = Command::new(env!("CARGO_BIN_EXE_gtvp"))
        .args(["sweep", &spec.display().to_string(), "--quiet"])
        .output()
        .expect("gtvp runs");
    let stderr = String::from_utf8_lossy(&run.stderr).into_owned();
    assert_eq!(run.status.code(), Some(1), "{stderr}");
    stderr
}

#[test]
fn a_bad_spec_is_an_error_with_file_line_and_field() {
    let dir = scratch("sweep_bad");
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("bad.toml");
    std::fs::write(
        &path,
        "scenes = [\"crossing\"]\n[planner]\nscale = [1.3, 0.5]\n",
    )
    .expect("write");
    let stderr = refused(&path);
    assert!(
        stderr.contains(
            "bad.toml:3:9: [planner], field `scale`: 0.5: must be a number of at least 1"
        ),
        "{stderr}"
    );
    std::fs::write(&path, "scenes = [\"no_such_scene\"]\n").expect("write");
    let stderr = refused(&path);
    assert!(
        stderr.contains("scene `no_such_scene`: ") && stderr.contains("no scene of that name"),
        "{stderr}"
    );
}
