//! The vendored three.js release (npm `three@0.180.0`, MIT licence in
//! `vendor/three/LICENSE`), embedded at build time: the minified core and module builds and
//! the OrbitControls add-on. `vendor/three/fetch.sh` re-fetches them and checks npm's integrity
//! hash and `SHA256SUMS`.

/// three.js version embedded.
pub const VERSION: &str = "0.180.0";
/// `build/three.core.min.js`.
pub const CORE: &str = include_str!("../vendor/three/three.core.min.js");
/// `build/three.module.min.js` (imports `./three.core.min.js`).
pub const MODULE: &str = include_str!("../vendor/three/three.module.min.js");
/// `examples/jsm/controls/OrbitControls.js` (imports `three`).
pub const ORBIT_CONTROLS: &str = include_str!("../vendor/three/OrbitControls.js");
/// three.js's MIT licence, carried into every page.
pub const LICENSE: &str = include_str!("../vendor/three/LICENSE");
