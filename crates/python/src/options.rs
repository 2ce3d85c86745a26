//! Environment options from Python keyword arguments: the `[environment]` section of an
//! experiment file, read by the environment crate's own deserialiser (`deny_unknown_fields`),
//! so that every key of the files is accepted by the same name and an unknown or mistyped
//! one is the same error.

use crate::errors;
use armgym_env::{EnvConfig, EnvSpec};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use std::path::Path;
use std::sync::Arc;

/// Where option errors say they come from.
const SOURCE: &str = "<environment options>";

/// A Python value as a TOML value (`key` names it in errors): bool, int, float, str, dicts
/// (sub-tables such as `ik`) and lists; NumPy scalars through their `int`/`float` forms.
fn to_toml(key: &str, v: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(v.extract()?));
    }
    if v.is_instance_of::<PyInt>() {
        let i: i64 = v.extract().map_err(|_| {
            PyValueError::new_err(format!("environment option `{key}`: integer out of range"))
        })?;
        return Ok(toml::Value::Integer(i));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(v.extract()?));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        return Ok(toml::Value::Table(to_table(Some(key), d)?));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let items: Vec<Bound<'_, PyAny>> = v.extract()?;
        return items
            .iter()
            .enumerate()
            .map(|(i, x)| to_toml(&format!("{key}[{i}]"), x))
            .collect::<PyResult<Vec<_>>>()
            .map(toml::Value::Array);
    }
    // NumPy scalars and other numbers: integers first, so that 3 stays an integer.
    if v.hasattr("__index__")? {
        if let Ok(i) = v.extract::<i64>() {
            return Ok(toml::Value::Integer(i));
        }
    }
    if let Ok(f) = v.extract::<f64>() {
        return Ok(toml::Value::Float(f));
    }
    Err(PyTypeError::new_err(format!(
        "environment option `{key}`: expected a bool, number, string, list or dict, got {}",
        v.get_type().name()?
    )))
}

/// A dict of options as a TOML table; `prefix` names a sub-table in errors.
fn to_table(prefix: Option<&str>, d: &Bound<'_, PyDict>) -> PyResult<toml::Table> {
    let mut t = toml::Table::new();
    for (k, v) in d.iter() {
        let k: String = k.extract().map_err(|_| {
            PyTypeError::new_err("environment option names must be strings".to_string())
        })?;
        let full = match prefix {
            Some(p) => format!("{p}.{k}"),
            None => k.clone(),
        };
        if v.is_none() {
            // None: the option's default, as when the key is absent from a file.
            continue;
        }
        t.insert(k, to_toml(&full, &v)?);
    }
    Ok(t)
}

/// The configuration the options describe (keys of `[environment]`; absent ones default).
///
/// # Errors
/// `ValueError` naming an unknown or mistyped option, or a value out of range.
pub fn config(options: Option<&Bound<'_, PyDict>>) -> PyResult<EnvConfig> {
    let table = match options {
        Some(d) => to_table(None, d)?,
        None => toml::Table::new(),
    };
    let config: EnvConfig =
        toml::Value::Table(table)
            .try_into()
            .map_err(|e: toml::de::Error| {
                PyValueError::new_err(format!(
                    "{SOURCE}: {}",
                    e.to_string().trim_end().replace('\n', " ")
                ))
            })?;
    config
        .validate(Path::new(SOURCE), "")
        .map_err(errors::env)?;
    Ok(config)
}

/// The environment of robot file `robot` with `options`.
///
/// # Errors
/// `FileNotFoundError` for a missing robot file; `ValueError` for a bad option, an unknown
/// task (listing the file's tasks) or a bad robot file (naming file and key).
pub fn spec(robot: &Path, options: Option<&Bound<'_, PyDict>>) -> PyResult<Arc<EnvSpec>> {
    errors::require_file(robot, "robot file")?;
    let config = config(options)?;
    EnvSpec::load(robot, config)
        .map(Arc::new)
        .map_err(errors::env)
}

/// A TOML value as a Python object (tables as dicts).
pub fn from_toml<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        toml::Value::String(s) => s.into_pyobject(py)?.into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(f) => f.into_pyobject(py)?.into_any(),
        toml::Value::Boolean(b) => b.into_pyobject(py)?.to_owned().into_any(),
        toml::Value::Datetime(d) => d.to_string().into_pyobject(py)?.into_any(),
        toml::Value::Array(a) => {
            let items = a
                .iter()
                .map(|x| from_toml(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any()
        }
        toml::Value::Table(t) => table_to_dict(py, t)?.into_any(),
    })
}

/// A TOML table as a Python dict.
pub fn table_to_dict<'py>(py: Python<'py>, t: &toml::Table) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, v) in t {
        d.set_item(k, from_toml(py, v)?)?;
    }
    Ok(d)
}

/// A configuration written out in full (every key, the IK settings explicit) as a dict of
/// options, e.g. to build the same environment again.
pub fn config_to_dict<'py>(py: Python<'py>, c: &EnvConfig) -> PyResult<Bound<'py, PyDict>> {
    let v = toml::Value::try_from(c.explicit())
        .map_err(|e| PyValueError::new_err(format!("cannot write the configuration: {e}")))?;
    match &v {
        toml::Value::Table(t) => table_to_dict(py, t),
        _ => Err(PyValueError::new_err("configuration is not a table")),
    }
}

/// `env_options(**options) -> dict`: the options checked and written out in full (every
/// `[environment]` key with its value, defaults included); raises `ValueError` as `make` does.
#[pyfunction]
#[pyo3(signature = (**options))]
pub fn env_options<'py>(
    py: Python<'py>,
    options: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    config_to_dict(py, &config(options)?)
}
