//! `vibrissa whisker`: parameters and derived quantities.

use crate::output::{emit, num};
use crate::whisker_arg::WhiskerArgs;
use serde_json::json;

/// Flags of `vibrissa whisker`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    whisker: WhiskerArgs,
    /// Print a JSON summary.
    #[arg(long)]
    json: bool,
}

pub fn run(a: &Args) -> anyhow::Result<()> {
    let w = a.whisker.load()?;
    let v = json!({
        "b_m": num(w.base_radius()),
        "alpha": num(w.conicity()),
        "E_Pa": num(w.youngs_modulus()),
        "rho_kg_m3": num(w.density()),
        "zeta": num(w.damping_ratio()),
        "s_tip": num(w.s_tip()),
        "length_m": num(w.length()),
        "real_length_m": num(w.real_length()),
        "tip_radius_m": num(w.tip_radius()),
        "k_s": num(w.k()),
        "ei_base_Nm2": num(w.bending_stiffness_base()),
        "mass_kg": num(w.mass()),
        "inertia_base_kg_m2": num(w.rotational_inertia_base()),
        "wave_speed_scale_m_per_s": num(w.wave_speed_scale()),
    });
    let text = format!(
        "base radius b            {:.4e} m\n\
         conicity alpha           {:.4e} rad\n\
         Young's modulus E        {:.4e} Pa\n\
         density rho              {:.4e} kg/m^3\n\
         damping ratio zeta       {}\n\
         tip truncation s_tip     {}\n\
         cone length L = b/alpha  {:.4e} m\n\
         real length L(1-s_tip)   {:.4e} m\n\
         tip radius               {:.4e} m\n\
         timescale k              {:.4e} s\n\
         EI at the base           {:.4e} N m^2\n\
         mass                     {:.4e} kg\n\
         inertia about the base   {:.4e} kg m^2\n\
         alpha sqrt(E/rho)        {:.4} m/s\n",
        w.base_radius(),
        w.conicity(),
        w.youngs_modulus(),
        w.density(),
        w.damping_ratio(),
        w.s_tip(),
        w.length(),
        w.real_length(),
        w.tip_radius(),
        w.k(),
        w.bending_stiffness_base(),
        w.mass(),
        w.rotational_inertia_base(),
        w.wave_speed_scale(),
    );
    emit(a.json, &v, &text)
}
