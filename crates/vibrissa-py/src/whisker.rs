//! The whisker (Table 1), its statics (Table 2, Eq. 12) and its exact conical eigenmodes (Eq. 5).

use crate::convert::{arr, arr2, invalid, lib_err, samples};
use numpy::{PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use vibrissa::modes::{Boundary, ModeSet};
use vibrissa::statics::{self, Setup};
use vibrissa::{Tip, Whisker};

/// An elastic truncated cone (§2.3, Table 1): Python's `vibrissa.Whisker`.
///
/// Built from its parameters (SI; at most one of `tip_radius`, `length`, `s_tip`, default
/// s_tip = 0.05; ζ default 0.041) or as a preset; derived quantities are properties, named as the
/// keys of `vibrissa whisker --json` without their unit suffix.
///
/// >>> import vibrissa
/// >>> w = vibrissa.Whisker(b=88e-6, alpha=1.8e-3, E=3.3e9, rho=1100.0)
/// >>> w == vibrissa.Whisker.preset("rat-c1"), round(w.length, 5)
/// (True, 0.04889)
#[pyclass(name = "Whisker", module = "vibrissa", frozen, eq, from_py_object)]
#[derive(Clone, Copy, PartialEq)]
pub struct PyWhisker(pub Whisker);

#[pymethods]
impl PyWhisker {
    #[new]
    #[pyo3(signature = (*, b, alpha, E, rho, zeta = vibrissa::whisker::PRESET_ZETA, tip_radius = None, length = None, s_tip = None))]
    #[allow(non_snake_case, clippy::too_many_arguments)]
    fn new(
        b: f64,
        alpha: f64,
        E: f64,
        rho: f64,
        zeta: f64,
        tip_radius: Option<f64>,
        length: Option<f64>,
        s_tip: Option<f64>,
    ) -> PyResult<Self> {
        let tip = match (tip_radius, length, s_tip) {
            (None, None, None) => Tip::Truncation(vibrissa::whisker::PRESET_S_TIP),
            (Some(r), None, None) => Tip::Radius(r),
            (None, Some(l), None) => Tip::Length(l),
            (None, None, Some(s)) => Tip::Truncation(s),
            _ => {
                return Err(invalid(
                    "tip_radius/length/s_tip",
                    "more than one",
                    "at most one of tip_radius, length, s_tip",
                ));
            }
        };
        Whisker::new(b, alpha, E, rho, zeta, tip)
            .map(PyWhisker)
            .map_err(lib_err)
    }

    /// A built-in whisker of Table 1: `"artificial"` or `"rat-c1"`.
    #[staticmethod]
    fn preset(name: &str) -> PyResult<Self> {
        Whisker::preset(name).map(PyWhisker).map_err(lib_err)
    }

    /// The whisker read from a TOML file (keys b, alpha, E, rho, zeta, tip_radius | length | s_tip).
    #[staticmethod]
    fn from_toml(path: std::path::PathBuf) -> PyResult<Self> {
        vibrissa_io::whisker_toml::read_whisker(&path)
            .map(PyWhisker)
            .map_err(crate::convert::io_err)
    }

    /// The same whisker with another damping ratio ζ in [0, 1).
    fn with_zeta(&self, zeta: f64) -> PyResult<Self> {
        self.0.with_zeta(zeta).map(PyWhisker).map_err(lib_err)
    }

    /// The same whisker with another tip truncation s_tip in [0, 1).
    fn with_s_tip(&self, s_tip: f64) -> PyResult<Self> {
        self.0
            .with_tip(Tip::Truncation(s_tip))
            .map(PyWhisker)
            .map_err(lib_err)
    }

    /// Base radius b (m).
    #[getter]
    fn b(&self) -> f64 {
        self.0.base_radius()
    }
    /// Conicity α (rad).
    #[getter]
    fn alpha(&self) -> f64 {
        self.0.conicity()
    }
    /// Young's modulus E (Pa).
    #[getter(E)]
    #[allow(non_snake_case)]
    fn young(&self) -> f64 {
        self.0.youngs_modulus()
    }
    /// Density ρ (kg/m³).
    #[getter]
    fn rho(&self) -> f64 {
        self.0.density()
    }
    /// Modal damping ratio ζ.
    #[getter]
    fn zeta(&self) -> f64 {
        self.0.damping_ratio()
    }
    /// Tip truncation s_tip (normalized coordinate of the tip).
    #[getter]
    fn s_tip(&self) -> f64 {
        self.0.s_tip()
    }
    /// Cone length L = b/α (m), from the virtual tip to the base.
    #[getter]
    fn length(&self) -> f64 {
        self.0.length()
    }
    /// Real length L(1 − s_tip) (m).
    #[getter]
    fn real_length(&self) -> f64 {
        self.0.real_length()
    }
    /// Tip radius b·s_tip (m).
    #[getter]
    fn tip_radius(&self) -> f64 {
        self.0.tip_radius()
    }
    /// Time scale k = 2L²/b·√(ρ/E) (s) of Eq. 5: f_i = μ_i/(2πk).
    #[getter]
    fn k(&self) -> f64 {
        self.0.k()
    }
    /// Bending stiffness at the base EI(1) = Eπb⁴/4 (N·m²).
    #[getter]
    fn ei_base(&self) -> f64 {
        self.0.bending_stiffness_base()
    }
    /// Mass of the truncated cone (kg).
    #[getter]
    fn mass(&self) -> f64 {
        self.0.mass()
    }
    /// Rotational inertia about the base (kg·m²).
    #[getter]
    fn inertia_base(&self) -> f64 {
        self.0.rotational_inertia_base()
    }
    /// The speed scale α√(E/ρ) (m/s) of the deflection wave (§3.3.1).
    #[getter]
    fn wave_speed_scale(&self) -> f64 {
        self.0.wave_speed_scale()
    }
    /// Frequency f = μ/(2πk) (Hz) of a dimensionless eigenvalue μ.
    fn frequency_hz(&self, mu: f64) -> f64 {
        self.0.frequency_hz(mu)
    }
    /// Contact coordinate ε = 1 − d/L of a radial distance d (m) from the base.
    fn contact_from_distance(&self, d: f64) -> PyResult<f64> {
        self.0.contact_from_distance(d).map_err(lib_err)
    }
    /// Radial distance d = L(1 − ε) (m) of a contact ε, checked to lie in (s_tip, 1).
    fn distance_from_contact(&self, contact: f64) -> PyResult<f64> {
        let eps = self.0.check_contact(contact).map_err(lib_err)?;
        Ok(self.0.distance_from_contact(eps))
    }

    /// Parameters and derived quantities under the keys of `vibrissa whisker --json` (SI, the
    /// unit in each key's name).
    #[allow(clippy::wrong_self_convention)] // the Python method's name; `self` is borrowed by PyO3
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let w = &self.0;
        let d = PyDict::new(py);
        for (k, v) in [
            ("b_m", w.base_radius()),
            ("alpha", w.conicity()),
            ("E_Pa", w.youngs_modulus()),
            ("rho_kg_m3", w.density()),
            ("zeta", w.damping_ratio()),
            ("s_tip", w.s_tip()),
            ("length_m", w.length()),
            ("real_length_m", w.real_length()),
            ("tip_radius_m", w.tip_radius()),
            ("k_s", w.k()),
            ("ei_base_Nm2", w.bending_stiffness_base()),
            ("mass_kg", w.mass()),
            ("inertia_base_kg_m2", w.rotational_inertia_base()),
            ("wave_speed_scale_m_per_s", w.wave_speed_scale()),
        ] {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    fn __repr__(&self) -> String {
        let w = &self.0;
        format!(
            "Whisker(b={:e}, alpha={:e}, E={:e}, rho={:e}, zeta={}, s_tip={})",
            w.base_radius(),
            w.conicity(),
            w.youngs_modulus(),
            w.density(),
            w.damping_ratio(),
            w.s_tip()
        )
    }

    /// Pickling (Dask ships whiskers to its workers): rebuilt by `Whisker(**kwargs)`.
    fn __getnewargs_ex__<'py>(&self, py: Python<'py>) -> PyResult<((), Bound<'py, PyDict>)> {
        let w = &self.0;
        let kwargs = PyDict::new(py);
        kwargs.set_item("b", w.base_radius())?;
        kwargs.set_item("alpha", w.conicity())?;
        kwargs.set_item("E", w.youngs_modulus())?;
        kwargs.set_item("rho", w.density())?;
        kwargs.set_item("zeta", w.damping_ratio())?;
        kwargs.set_item("s_tip", w.s_tip())?;
        Ok(((), kwargs))
    }
}

fn setup(name: &str) -> PyResult<Setup> {
    match name {
        "fixed" => Ok(Setup::Fixed),
        "rotating" => Ok(Setup::Rotating),
        other => Err(invalid(
            "experiment",
            format!("'{other}'"),
            "'fixed' or 'rotating'",
        )),
    }
}

/// Quasi-static torque and curvature rates of a contact (Table 2, Eq. 12).
#[pyfunction]
fn statics_rates(
    py: Python<'_>,
    whisker: PyWhisker,
    experiment: &str,
    contact: f64,
) -> PyResult<Py<PyDict>> {
    let w = whisker.0;
    let exp = setup(experiment)?;
    let eps = w.check_contact(contact).map_err(lib_err)?;
    let torque = statics::torque_rate(&w, exp, eps).map_err(lib_err)?;
    let curvature = statics::curvature_rate(&w, exp, eps).map_err(lib_err)?;
    let d = py_dict(py)?;
    d.set_item("contact", eps)?;
    d.set_item("distance_m", w.distance_from_contact(eps))?;
    d.set_item("torque_rate", torque)?;
    d.set_item("curvature_rate", curvature)?;
    d.set_item("x", w.distance_from_contact(eps) / w.length())?;
    if exp == Setup::Fixed {
        d.set_item("master_ordinate", statics::master_ordinate(&w, torque))?;
    }
    Ok(d.unbind())
}

/// The boundary of a mode problem from its name.
pub fn boundary(whisker: &Whisker, name: &str, contact: Option<f64>) -> PyResult<Boundary> {
    match (name, contact) {
        ("clamped-pinned", Some(eps)) => Ok(Boundary::ClampedPinned {
            contact: whisker.check_contact(eps).map_err(lib_err)?,
        }),
        ("clamped-pinned", None) => Err(invalid(
            "contact",
            "None",
            "a contact ε in (s_tip, 1) for boundary='clamped-pinned'",
        )),
        ("clamped-free", None) => Ok(Boundary::ClampedFree {
            tip: whisker.s_tip(),
        }),
        ("clamped-free", Some(_)) => Err(invalid(
            "contact",
            "a number",
            "None for boundary='clamped-free' (the free end is the whisker's tip, s_tip)",
        )),
        (other, _) => Err(invalid(
            "boundary",
            format!("'{other}'"),
            "'clamped-pinned' or 'clamped-free'",
        )),
    }
}

/// A set of exact conical eigenmodes (Eq. 5), held for evaluation on any grid.
#[pyclass(name = "_ModeSet", module = "vibrissa", frozen)]
pub struct PyModeSet {
    set: ModeSet,
    whisker: Whisker,
}

#[pymethods]
impl PyModeSet {
    /// Eigenvalues μ_i = kω_i.
    fn mu<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr(py, self.set.mus())
    }
    /// Frequencies f_i = μ_i/(2πk) (Hz).
    fn frequency_hz<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr(
            py,
            self.set
                .mus()
                .iter()
                .map(|&m| self.whisker.frequency_hz(m))
                .collect(),
        )
    }
    /// V_i''(1) for each mode.
    fn d2_base<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr(py, self.set.modes().iter().map(|m| m.d2_base()).collect())
    }
    /// ∫ s² V_i ds over the domain.
    fn integral_s2<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr(
            py,
            self.set.modes().iter().map(|m| m.integral_s2()).collect(),
        )
    }
    /// ∫ s² (1 − s) V_i ds over the domain.
    fn integral_s2_lever<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        arr(
            py,
            self.set
                .modes()
                .iter()
                .map(|m| m.integral_s2_lever())
                .collect(),
        )
    }
    /// The domain [start, 1] of the modes.
    fn domain(&self) -> (f64, f64) {
        (self.set.boundary().start(), 1.0)
    }
    /// V_i(s) (derivative 0) or its `derivative`-th derivative (1..3) on the grid `s`: shape (count, len(s)).
    fn shapes<'py>(
        &self,
        py: Python<'py>,
        s: PyReadonlyArray1<'py, f64>,
        derivative: usize,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        if derivative > 3 {
            return Err(invalid("derivative", derivative, "0, 1, 2 or 3"));
        }
        let s = samples(&s);
        let modes = self.set.modes();
        let rows = py.detach(|| {
            modes
                .iter()
                .map(|m| {
                    s.iter()
                        .map(|&x| m.derivatives(x).map(|d| d[derivative]))
                        .collect::<vibrissa::Result<Vec<f64>>>()
                })
                .collect::<vibrissa::Result<Vec<Vec<f64>>>>()
        });
        arr2(py, &rows.map_err(lib_err)?, s.len())
    }
    fn __len__(&self) -> usize {
        self.set.len()
    }
}

/// The first `count` exact eigenmodes of `whisker` for a boundary (Eq. 5).
#[pyfunction]
#[pyo3(signature = (whisker, boundary, contact, count))]
fn modes(
    py: Python<'_>,
    whisker: PyWhisker,
    boundary: &str,
    contact: Option<f64>,
    count: usize,
) -> PyResult<PyModeSet> {
    let w = whisker.0;
    let b = self::boundary(&w, boundary, contact)?;
    let set = py.detach(|| ModeSet::new(b, count)).map_err(lib_err)?;
    Ok(PyModeSet { set, whisker: w })
}

pub fn py_dict(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    Ok(PyDict::new(py))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyWhisker>()?;
    m.add_class::<PyModeSet>()?;
    m.add_function(wrap_pyfunction!(statics_rates, m)?)?;
    m.add_function(wrap_pyfunction!(modes, m)?)?;
    Ok(())
}
