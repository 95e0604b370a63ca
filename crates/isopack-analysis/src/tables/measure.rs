//! One sample's values for each structure table, from its packing and its
//! [`Analysis`] (backbone and definition-I metrics), through
//! isopack-structure's measurements.

use isopack_core::{ContactRecord, DVec3, Packing};
use isopack_structure::{
    bond_order, local_environment_fraction, most_frequent_environment, settle_rattlers,
    BondOrderParams, ForceSplit, SettleParams, Settled, ValenceForces,
};

use super::{TableId, ENVIRONMENT_CUTOFFS, TABLE_I_CUTOFFS};
use crate::paper::structure::{self as paper, Definition, Variant};
use crate::{Analysis, AnalysisError};

/// One sample's values: (row variant, column key, value).
pub type SampleRows = Vec<(Variant, String, f64)>;

/// Half-width of the (Q4, Q6) boxes of Tables VII and VIII.
const ENVIRONMENT_HALF_WIDTH: f64 = 0.05;
/// Normal force of a settled rattler's contact per unit of its force in
/// the settling, in a²P: the paper's "small" random forces, far below the
/// backbone's force threshold (1e-4 a²P), so that these contacts are weak
/// and, frictionless, carry no tangential force.
const SETTLING_FORCE: f64 = 1e-8;

/// Measures one sample of `state` for table `id`. `seed` draws the random
/// forces of definition II (Tables II, V, VI); the other tables ignore it.
pub fn measure(
    id: TableId,
    state: &str,
    packing: &Packing,
    analysis: &Analysis,
    seed: u64,
) -> Result<SampleRows, AnalysisError> {
    match id {
        TableId::I => crystalline_order(packing),
        TableId::II | TableId::V => contacts_per_bead(packing, analysis, seed),
        TableId::VI => mobilisation(packing, analysis, seed),
        TableId::VII | TableId::VIII => environments(state, packing),
        TableId::AExtra => Ok(a_extra(packing, analysis)),
    }
}

/// Pushes `(variant, key, value)` for every value that exists.
fn put(rows: &mut SampleRows, variant: Variant, key: &str, value: Option<f64>) {
    if let Some(v) = value {
        rows.push((variant, key.to_string(), v));
    }
}

fn crystalline_order(packing: &Packing) -> Result<SampleRows, AnalysisError> {
    let mut rows = SampleRows::new();
    for dc in TABLE_I_CUTOFFS {
        let o = bond_order(packing, BondOrderParams::paper(dc))?;
        let var = Variant::Cutoff(dc);
        put(&mut rows, var, "Z", Some(o.bonds_per_bead));
        put(&mut rows, var, "Zcr", Some(o.crystalline_bonds_per_bead));
        put(&mut rows, var, "Q6", Some(o.global_q6));
        put(&mut rows, var, "Q6loc", o.mean_local_q6);
        put(&mut rows, var, "Q6loc_cr", o.mean_local_q6_crystalline);
        put(&mut rows, var, "xcr", Some(o.crystalline_fraction));
        put(&mut rows, var, "ncr", o.mean_cluster_size);
    }
    Ok(rows)
}

/// Resolutions of Table V's near-pair count (key, gap in a): about 20 and
/// 200 times the contact deflection κ⁻¹ at 1 kPa.
const NEAR_GAPS: [(&str, f64); 2] = [("x2_gap_1e-4", 1e-4), ("x2_gap_1e-3", 1e-3)];

/// x_i under definitions I and II, definition II's coordination against
/// eq. 33, and x2^II when pairs nearer than a small gap count as contacts
/// (could the paper's x2^II = 0 be a coarser contact count?).
fn contacts_per_bead(
    packing: &Packing,
    analysis: &Analysis,
    seed: u64,
) -> Result<SampleRows, AnalysisError> {
    let m = &analysis.metrics;
    let settled = settled(packing, analysis, seed)?;
    let mut rows = SampleRows::new();
    let (one, two) = (
        Variant::Definition(Definition::I),
        Variant::Definition(Definition::II),
    );
    let second = settled.contact_distribution();
    for i in 0..=11 {
        let key = format!("x{i}");
        put(&mut rows, one, &key, m.contact_distribution.get(i).copied());
        put(&mut rows, two, &key, second.get(i).copied());
    }
    let n = m.n.max(1) as f64;
    let rr = settled.rattler_pairs as f64 / n;
    put(&mut rows, one, "z", Some(m.z));
    put(&mut rows, two, "z", Some(settled.z()));
    put(&mut rows, two, "z_eq33", Some(m.z + 6.0 * m.x0 - 2.0 * rr));
    put(&mut rows, two, "rr_per_bead", Some(rr));
    let rattlers = analysis.backbone.rattlers.len();
    let per_rattler = settled.contacts.len() as f64 / rattlers as f64;
    put(
        &mut rows,
        two,
        "new_per_rattler",
        (rattlers > 0).then_some(per_rattler),
    );
    let changed = (0..m.n)
        .filter(|&b| analysis.backbone.valence[b] == 2 && settled.valence[b] > 2)
        .count();
    put(&mut rows, two, "divalent_changed", Some(changed as f64));
    for (key, gap) in NEAR_GAPS {
        let valence = settled.valence_within(packing, &analysis.backbone, gap)?;
        let divalent = valence.iter().filter(|&&v| v == 2).count();
        put(&mut rows, two, key, Some(divalent as f64 / n));
    }
    put(
        &mut rows,
        two,
        "unsettled",
        Some(settled.unsettled.len() as f64),
    );
    put(&mut rows, two, "max_residual", Some(settled.max_residual));
    Ok(rows)
}

fn settled(packing: &Packing, analysis: &Analysis, seed: u64) -> Result<Settled, AnalysisError> {
    Ok(settle_rattlers(
        packing,
        &analysis.backbone,
        SettleParams::new(seed),
    )?)
}

/// Table VI under definitions I (the backbone's contacts and valences) and
/// II (with the settled rattlers' contacts, of force SETTLING_FORCE × λ
/// and no tangential force, and the valences after settling), split at the
/// backbone's ⟨N⟩ in both.
fn mobilisation(
    packing: &Packing,
    analysis: &Analysis,
    seed: u64,
) -> Result<SampleRows, AnalysisError> {
    let backbone = &analysis.backbone;
    let reference = analysis.metrics.mean_normal_force.unwrap_or(0.0);
    let settled = settled(packing, analysis, seed)?;
    let new: Vec<ContactRecord> = settled
        .contacts
        .iter()
        .zip(&settled.forces)
        .map(|(&(i, j), &f)| ContactRecord {
            i,
            j,
            branch: DVec3::ZERO,
            normal_force: f * SETTLING_FORCE,
            tangential: DVec3::ZERO,
        })
        .collect();
    let mut records: Vec<&ContactRecord> = backbone
        .contacts
        .iter()
        .map(|&c| &packing.contacts[c])
        .collect();
    let mut rows = SampleRows::new();
    let one = Variant::Definition(Definition::I);
    split_by_valence(&mut rows, one, &records, &backbone.valence, reference);
    records.extend(&new);
    let two = Variant::Definition(Definition::II);
    split_by_valence(&mut rows, two, &records, &settled.valence, reference);
    Ok(rows)
}

/// X1, M1, M2 of all `records` and N, X1, M1, M2 of those touching beads of
/// valence 2 and 3 (keys `_2`, `_3`).
fn split_by_valence(
    rows: &mut SampleRows,
    variant: Variant,
    records: &[&ContactRecord],
    valences: &[u32],
    reference: f64,
) {
    let mut put_split = |suffix: &str, f: &ForceSplit| {
        put(rows, variant, &format!("X1{suffix}"), f.x1);
        put(rows, variant, &format!("M1{suffix}"), f.m1);
        put(rows, variant, &format!("M2{suffix}"), f.m2);
    };
    put_split("", &ForceSplit::new(records.iter().copied(), reference));
    let mut means = Vec::new();
    for valence in [2, 3] {
        let split = ValenceForces::of(records, valences, valence, reference).forces;
        if split.contacts > 0 {
            put_split(&format!("_{valence}"), &split);
            means.push((valence, split.mean_normal_force));
        }
    }
    for (valence, mean) in means {
        put(rows, variant, &format!("N{valence}"), mean);
    }
}

fn environments(state: &str, packing: &Packing) -> Result<SampleRows, AnalysisError> {
    let mut rows = SampleRows::new();
    for dc in ENVIRONMENT_CUTOFFS {
        let o = bond_order(packing, BondOrderParams::paper(dc))?;
        let var = Variant::Cutoff(dc);
        let frac = |c| Some(local_environment_fraction(&o, c, ENVIRONMENT_HALF_WIDTH));
        put(
            &mut rows,
            var,
            "dis",
            paper::disordered_centre(state, dc).and_then(frac),
        );
        put(&mut rows, var, "fcc", frac(paper::FCC_CENTRE));
        put(&mut rows, var, "hcp", frac(paper::HCP_CENTRE));
        if let Some(mode) = most_frequent_environment(&o, ENVIRONMENT_HALF_WIDTH) {
            put(&mut rows, var, "q4_mode", Some(mode.0));
            put(&mut rows, var, "q6_mode", Some(mode.1));
            put(&mut rows, var, "dis_mode", frac(mode));
        }
    }
    Ok(rows)
}

fn a_extra(packing: &Packing, analysis: &Analysis) -> SampleRows {
    let m = &analysis.metrics;
    let w = Variant::Whole;
    let mut rows = SampleRows::new();
    put(&mut rows, w, "z", Some(m.z));
    put(&mut rows, w, "Z5_3", m.z5_3);
    let delta_phi = m.z5_3.filter(|_| m.z > 0.0).map(|z53| {
        3f64.powf(5.0 / 3.0)
            * m.solid_fraction.cbrt()
            * z53
            * (std::f64::consts::PI / m.z).powf(2.0 / 3.0)
            / packing.material.kappa()
    });
    put(&mut rows, w, "delta_phi", delta_phi);
    put(&mut rows, w, "triangles", m.motifs.triangles_per_bead);
    put(
        &mut rows,
        w,
        "tetrahedra",
        m.motifs.tetrahedron_bead_fraction,
    );
    rows
}
