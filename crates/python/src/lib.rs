//! Python bindings of armgym: the extension module `armgym._armgym` under the Python package
//! `armgym` (crates/python/armgym), built by maturin (`pip install ./crates/python`).
//!
//! The module holds the native halves; the package's Python files put the Gymnasium face on
//! them (spaces, the `Dict` observation, the vector-env info dictionaries, registration):
//!
//! - [`vec_env::PyVecEnv`] (`VecEnv`): N environments ([`armgym_env::VecEnv`]) stepped in
//!   parallel with the GIL released, observations written by Rust into fresh NumPy arrays.
//! - [`env::PyEnv`] (`Env`): one environment ([`armgym_env::Env`]), explicit reset, each step's
//!   observation dictionary and info built here (the per-step Python overhead is what counts).
//! - [`robot::PyRobot`] (`Robot`): batch forward kinematics, Jacobians, IK and self-collision.
//! - [`policy::PyPolicy`] (`Policy`): a trained run's actor, acting as `armgym eval` does.
//!
//! Environment options are the `[environment]` keys of the experiment files, by name: the
//! keyword arguments become a TOML table that the environment crate's own deserialiser reads
//! ([`options`]), so an unknown name is the same error it is in a file. Errors reach Python as
//! `ValueError` (bad option or input, naming it), `FileNotFoundError` (a missing file, naming
//! it) or `TypeError`; nothing here panics on user input.

mod arrays;
mod env;
mod errors;
mod options;
mod policy;
mod robot;
mod vec_env;

use pyo3::prelude::*;

/// The extension module `armgym._armgym`.
#[pymodule]
#[pyo3(name = "_armgym")]
fn armgym_python(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<vec_env::PyVecEnv>()?;
    m.add_class::<env::PyEnv>()?;
    m.add_class::<robot::PyRobot>()?;
    m.add_class::<policy::PyPolicy>()?;
    let reasons: Vec<&str> = armgym_env::EndReason::ALL
        .iter()
        .map(|r| r.name())
        .collect();
    m.add("END_REASONS", reasons)?;
    m.add("OBS_LEN", armgym_env::OBS_LEN)?;
    m.add("ACTION_LEN", armgym_env::ACTION_LEN)?;
    m.add("GOAL_LEN", armgym_env::GOAL_LEN)?;
    m.add_function(wrap_pyfunction!(options::env_options, m)?)?;
    Ok(())
}
