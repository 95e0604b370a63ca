//! `isopack analyse PACKING...`: backbone, coordination, force moments,
//! stress and residuals, rigidity and crystalline order of each packing,
//! through isopack-analysis (the same function the xtask uses).

use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::Args;
use isopack_analysis::{analyse, Analysis, AnalysisParams, Column, RigiditySummary, StateResult};
use isopack_core::Packing;
use isopack_structure::{bond_order, BondOrder, BondOrderParams, Threshold};
use serde_json::{json, Map, Value};

use crate::load::{load, DumpArgs};
use crate::mechanics::Mechanics;
use crate::output;

/// Bond cutoff of the crystalline-order indicators, in a (Table I: 1.35).
const ORDER_CUTOFF: f64 = 1.35;

/// Options of `isopack analyse`.
#[derive(Args, Debug)]
pub struct AnalyseArgs {
    /// Isopack snapshots or LAMMPS text dumps of the beads.
    #[arg(required = true)]
    pub packings: Vec<PathBuf>,
    /// Print one JSON object (the table-iv.json keys phi, z_star, x0, x2, Z2, M1, M2,
    /// h_per_dof, z0, with the full metrics, rigidity, stress and order).
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub measure: MeasureArgs,
    #[command(flatten)]
    pub dump: DumpArgs,
}

/// How each packing is measured: the rattler rule and the rigidity check
/// (shared by `isopack analyse` and `isopack table`).
#[derive(Args, Debug, Clone, Copy)]
pub struct MeasureArgs {
    /// Skip the rigidity check (the costly part: a sparse Cholesky factorisation).
    #[arg(long)]
    pub no_rigidity: bool,
    /// A contact carries force when its normal force exceeds this, in a²P
    /// (Sec. III E 1) [default: 1e-4, the paper's]
    #[arg(long, value_name = "F")]
    pub force_tolerance: Option<f64>,
    /// Fewest force-carrying contacts that keep a bead in the backbone
    /// [default: the paper's, 4 without friction, 2 with]
    #[arg(long, value_name = "K")]
    pub min_contacts: Option<usize>,
}

impl MeasureArgs {
    /// The analysis these options ask for on `packing`: the paper's rule
    /// where no option overrides it. A rule out of range is an error
    /// naming the option.
    fn params(&self, packing: &Packing) -> anyhow::Result<AnalysisParams> {
        let mut params = AnalysisParams::default();
        if self.no_rigidity {
            params.rigidity = None;
        }
        if self.force_tolerance.is_some() || self.min_contacts.is_some() {
            let paper = Threshold::paper(packing.material.friction());
            let rule = Threshold::new(
                self.min_contacts.unwrap_or(paper.min_contacts()),
                self.force_tolerance.unwrap_or(paper.force_tolerance()),
            )
            .context("--min-contacts / --force-tolerance")?;
            params.threshold = Some(rule);
        }
        Ok(params)
    }
}

/// One packing's measurements.
pub struct Measured {
    /// The packing.
    pub packing: Packing,
    /// Backbone, metrics, rigidity.
    pub analysis: Analysis,
    /// Stress and equilibrium residuals.
    pub mechanics: Mechanics,
    /// Crystalline order at dc = 1.35 a.
    pub order: BondOrder,
}

/// Runs `isopack analyse`.
pub fn run(args: &AnalyseArgs) -> anyhow::Result<()> {
    let mut objects = Vec::with_capacity(args.packings.len());
    for path in &args.packings {
        let packing = load(path, &args.dump)?.packing;
        let m = measure(packing, &args.measure)
            .map_err(|e| e.context(format!("analysing `{}`", path.display())))?;
        if args.json {
            objects.push(to_json(path, &m));
        } else {
            output::line(&to_text(path, &m))?;
        }
    }
    if !args.json {
        return Ok(());
    }
    let object = match <[Value; 1]>::try_from(objects) {
        Ok([one]) => one,
        Err(many) => json!({ "packings": many }),
    };
    output::line(&serde_json::to_string_pretty(&object)?)
}

/// Analyses `packing` as `options` ask.
pub fn measure(packing: Packing, options: &MeasureArgs) -> anyhow::Result<Measured> {
    let analysis = analyse(&packing, &options.params(&packing)?)?;
    let mechanics = Mechanics::of(&packing, &analysis.backbone.in_backbone);
    let order = bond_order(&packing, BondOrderParams::paper(ORDER_CUTOFF))?;
    Ok(Measured {
        packing,
        analysis,
        mechanics,
        order,
    })
}

/// The table columns of one sample, by their `table-iv.json` keys.
pub fn columns(analysis: &Analysis) -> Map<String, Value> {
    let mut one = StateResult::default();
    one.push(analysis);
    Column::ALL
        .into_iter()
        .filter_map(|c| one.stat(c).map(|s| (c.key().to_string(), json!(s.mean))))
        .collect()
}

fn to_json(path: &Path, m: &Measured) -> Value {
    let mut object = columns(&m.analysis);
    let extra = json!({
        "file": path.display().to_string(),
        "n": m.packing.n(),
        "pressure": m.mechanics.pressure,
        "mechanics": m.mechanics,
        "metrics": m.analysis.metrics,
        "rigidity": m.analysis.rigidity,
        "order": m.order,
    });
    if let Value::Object(extra) = extra {
        object.extend(extra);
    }
    Value::Object(object)
}

/// `v` with `digits` decimals, or a dash when it is undefined.
fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or("—".to_string(), |v| format!("{v:.digits$}"))
}

fn to_text(path: &Path, m: &Measured) -> String {
    let x = &m.analysis.metrics;
    let distribution: Vec<String> = x
        .contact_distribution
        .iter()
        .enumerate()
        .filter(|(_, f)| **f > 0.0)
        .map(|(i, f)| format!("x{i} = {:.2}%", 100.0 * f))
        .collect();
    let by_valence: Vec<String> = x
        .by_valence
        .iter()
        .filter(|v| v.forces.contacts > 0)
        .map(|v| {
            let f = &v.forces;
            format!(
                "c = {}: X1 = {}, M1 = {}, M2 = {} ({} contacts)",
                v.valence,
                opt(f.x1, 3),
                opt(f.m1, 3),
                opt(f.m2, 3),
                f.contacts
            )
        })
        .collect();
    let s = &m.mechanics;
    format!(
        "{}: n = {}, Φ = {:.5}\n\
         backbone: {} rattler(s) (x0 = {:.2}%), x2 = {:.2}%, z = {:.4}, z* = {}\n\
         contacts per bead: {}\n\
         normal forces: ⟨N⟩ = {} a²P, Z(2) = {}, Z(5/3) = {}\n\
         friction mobilisation: X1 = {}, M1 = {}, M2 = {}\n\
         contacts of beads of valence c: {}\n\
         stress: P = {:.6}, σ = diag({:.6}, {:.6}, {:.6}), largest stress error {:.1e}\n\
         residuals (backbone): max net force {:.1e} a²P, max net moment {:.1e} a³P\n\
         order (dc = {ORDER_CUTOFF} a): Q6 = {:.4}, crystalline fraction {:.4}\n\
         {}",
        path.display(),
        m.packing.n(),
        x.solid_fraction,
        m.analysis.backbone.rattlers.len(),
        100.0 * x.x0,
        100.0 * x.x2,
        x.z,
        opt(x.z_star, 4),
        distribution.join(", "),
        opt(x.mean_normal_force, 4),
        opt(x.z2, 4),
        opt(x.z5_3, 4),
        opt(x.forces.x1, 4),
        opt(x.forces.m1, 4),
        opt(x.forces.m2, 4),
        if by_valence.is_empty() {
            "—".to_string()
        } else {
            by_valence.join("; ")
        },
        s.pressure,
        s.stress[0][0],
        s.stress[1][1],
        s.stress[2][2],
        s.stress_error,
        s.max_force,
        s.max_moment,
        m.order.global_q6,
        m.order.crystalline_fraction,
        rigidity_text(
            m.analysis.rigidity.as_ref(),
            m.packing.material.friction().is_frictional()
        ),
    )
}

/// The rigidity line; z0 only with friction (eq. 35 counts 3 equations
/// per contact, the frictional model's).
fn rigidity_text(rigidity: Option<&RigiditySummary>, frictional: bool) -> String {
    let count = |v: Option<usize>| v.map_or("—".into(), |v| v.to_string());
    match rigidity {
        None => "rigidity: not checked (--no-rigidity)".to_string(),
        Some(r) if r.rigid => format!(
            "rigidity: rigid; k = {}, h = {}, h/N*_f = {}{}",
            count(r.k),
            count(r.h),
            opt(r.h_per_dof, 4),
            if frictional {
                format!(", z0 = {}", opt(r.z0, 4))
            } else {
                String::new()
            }
        ),
        Some(r) => format!(
            "rigidity: FLOPPY{}",
            r.failing_bead
                .map_or(String::new(), |b| format!(" (failing pivot at bead {b})"))
        ),
    }
}
