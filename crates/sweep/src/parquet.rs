//! `points.parquet`: the sorted points of a finished sweep or merge as one Parquet file for
//! pandas, polars and pyarrow. `points.jsonl` stays the journal that runs append to and
//! resume from; this file is rewritten from it whenever a run or a merge finishes.
//!
//! The columns are [`crate::table`]'s: flattened records, lists of numbers as Parquet lists,
//! a column of mixed JSON as text (its field's metadata says `"peel.json": "true"`).
//! The file's key-value metadata holds `peel.sweep` (the text of `sweep.json`: definition,
//! fingerprint, version of the run) and `peel.version` (the writer's version). Snappy
//! compression, one row group.

use std::collections::HashMap;
use std::path::Path;
use std::sync::Arc;

use arrow_array::types::Float64Type;
use arrow_array::{
    Array, ArrayRef, BooleanArray, Float64Array, Int64Array, ListArray, NullArray, RecordBatch,
    StringArray,
};
use arrow_schema::{DataType, Field, Schema};
use parquet::arrow::ArrowWriter;
use parquet::basic::Compression;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;

use crate::jsonl::write_atomic;
use crate::store::SWEEP_FILE;
use crate::table::{columns, Column, Values};
use crate::{PointResult, SweepError};

/// The Parquet file of a results directory.
pub const PARQUET_FILE: &str = "points.parquet";

/// Key of the file metadata holding the text of `sweep.json`.
pub const META_SWEEP: &str = "peel.sweep";
/// Key of the file metadata holding the writer's version.
pub const META_VERSION: &str = "peel.version";

/// The arrow array and field of one column.
fn array(c: &Column) -> (Field, ArrayRef) {
    let (dt, arr): (DataType, ArrayRef) = match &c.values {
        Values::Int(v) => (DataType::Int64, Arc::new(Int64Array::from(v.clone()))),
        Values::Float(v) => (DataType::Float64, Arc::new(Float64Array::from(v.clone()))),
        Values::Bool(v) => (DataType::Boolean, Arc::new(BooleanArray::from(v.clone()))),
        Values::Text(v) | Values::Json(v) => {
            (DataType::Utf8, Arc::new(StringArray::from(v.clone())))
        }
        Values::FloatList(v) => {
            let a = ListArray::from_iter_primitive::<Float64Type, _, _>(
                v.iter()
                    .map(|row| row.as_ref().map(|xs| xs.iter().map(|&x| Some(x)))),
            );
            (a.data_type().clone(), Arc::new(a))
        }
        Values::Null(n) => (DataType::Null, Arc::new(NullArray::new(*n))),
    };
    let mut field = Field::new(&c.name, dt, true);
    if matches!(c.values, Values::Json(_)) {
        field = field.with_metadata(HashMap::from([("peel.json".into(), "true".into())]));
    }
    (field, arr)
}

/// The Parquet bytes of `points` with `sweep_json` (the text of `sweep.json`) in the
/// metadata.
pub fn parquet_bytes(points: &[PointResult], sweep_json: &str) -> Result<Vec<u8>, String> {
    let (fields, arrays): (Vec<Field>, Vec<ArrayRef>) = columns(points).iter().map(array).unzip();
    let schema = Arc::new(Schema::new(fields));
    let batch = RecordBatch::try_new(schema.clone(), arrays).map_err(|e| e.to_string())?;
    let props = WriterProperties::builder()
        .set_compression(Compression::SNAPPY)
        .set_created_by(format!("peel {}", env!("CARGO_PKG_VERSION")))
        .set_key_value_metadata(Some(vec![
            KeyValue::new(META_SWEEP.into(), sweep_json.to_string()),
            KeyValue::new(META_VERSION.into(), env!("CARGO_PKG_VERSION").to_string()),
        ]))
        .build();
    let mut out = Vec::new();
    let mut w = ArrowWriter::try_new(&mut out, schema, Some(props)).map_err(|e| e.to_string())?;
    w.write(&batch).map_err(|e| e.to_string())?;
    w.close().map_err(|e| e.to_string())?;
    Ok(out)
}

/// Writes `dir/points.parquet` from `points` (sorted, as in `points.jsonl`) and the
/// directory's `sweep.json`, atomically.
pub fn write_parquet(dir: &Path, points: &[PointResult]) -> Result<(), SweepError> {
    let path = dir.join(PARQUET_FILE);
    let sweep_path = dir.join(SWEEP_FILE);
    let sweep_json =
        std::fs::read_to_string(&sweep_path).map_err(|e| SweepError::io("read", &sweep_path, e))?;
    let bytes = parquet_bytes(points, &sweep_json)
        .map_err(|e| SweepError::io("encode", &path, std::io::Error::other(e)))?;
    write_atomic(&path, "points.parquet.tmp", &bytes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use arrow_array::cast::AsArray;
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    use parquet::file::reader::{FileReader, SerializedFileReader};

    use crate::{Class, ClassifierSettings, ErrorKind, PointError};

    fn point(i: f64, class: Class, exponents: Vec<f64>, error: bool) -> PointResult {
        PointResult {
            class,
            stderr: vec![0.0; exponents.len()],
            exponents,
            period: (class == Class::Periodic).then_some(0.25),
            section_points: Some(2),
            t_transient: 50.0,
            t_measured: 1.5,
            wall_s: 0.5,
            version: "0.1.0".into(),
            error: error.then(|| PointError {
                kind: ErrorKind::Solver,
                message: "step size too small".into(),
            }),
            ..PointResult::empty(
                &peel_model::Params::new(i, 0.1, 1.0).unwrap(),
                &ClassifierSettings::default(),
            )
        }
    }

    #[test]
    fn round_trip_with_metadata() {
        let pts = vec![
            point(1e-3, Class::Periodic, vec![0.0, -1.5, -2.0, -3.0], false),
            point(1e-2, Class::Failed, vec![], true),
        ];
        let bytes = parquet_bytes(&pts, "{\"fingerprint\": \"abc\"}").unwrap();
        let bytes = bytes::Bytes::from(bytes);
        let meta = SerializedFileReader::new(bytes.clone()).unwrap();
        let kv = meta
            .metadata()
            .file_metadata()
            .key_value_metadata()
            .unwrap();
        let get = |k: &str| kv.iter().find(|e| e.key == k).and_then(|e| e.value.clone());
        assert_eq!(
            get(META_SWEEP).as_deref(),
            Some("{\"fingerprint\": \"abc\"}")
        );
        assert_eq!(
            get(META_VERSION).as_deref(),
            Some(env!("CARGO_PKG_VERSION"))
        );

        let mut rd = ParquetRecordBatchReaderBuilder::try_new(bytes)
            .unwrap()
            .build()
            .unwrap();
        let b = rd.next().unwrap().unwrap();
        assert_eq!(b.num_rows(), 2);
        let names: Vec<String> = b
            .schema()
            .fields()
            .iter()
            .map(|f| f.name().clone())
            .collect();
        assert_eq!(&names[..4], ["inertia", "mass", "velocity", "class"]);
        let inertia = b
            .column_by_name("inertia")
            .unwrap()
            .as_primitive::<Float64Type>();
        assert_eq!(inertia.values(), &[1e-3, 1e-2]);
        let class = b.column_by_name("class").unwrap().as_string::<i32>();
        assert_eq!((class.value(0), class.value(1)), ("periodic", "failed"));
        let ex = b.column_by_name("exponents").unwrap().as_list::<i32>();
        let first = ex.value(0);
        assert_eq!(
            first.as_primitive::<Float64Type>().values(),
            &[0.0, -1.5, -2.0, -3.0]
        );
        assert_eq!(ex.value(1).len(), 0);
        let kind = b.column_by_name("error.kind").unwrap().as_string::<i32>();
        assert!(kind.is_null(0));
        assert_eq!(kind.value(1), "solver");
        let period = b
            .column_by_name("period")
            .unwrap()
            .as_primitive::<Float64Type>();
        assert!(period.is_null(1) && period.value(0) == 0.25);
        let steps = b
            .column_by_name("stats.n_steps")
            .unwrap()
            .as_primitive::<arrow_array::types::Int64Type>();
        assert_eq!(steps.values(), &[0, 0]);
        assert!(b.column_by_name("settings.rtol").is_some());
        assert_eq!(
            b.column_by_name("liouville_mismatch").unwrap().data_type(),
            &DataType::Null
        );
    }
}
