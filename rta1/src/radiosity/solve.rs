//! Solving the radiosity system (thesis §3.7.5, Goral et al. 1984),
//!
//! ```text
//! Bᵢ = Eᵢ + ρᵢ Σⱼ Fᵢⱼ Bⱼ      — one system per channel: the Fᵢⱼ are shared, ρ and E are not,
//! ```
//!
//! three ways: Jacobi (every Bᵢ from the previous sweep), Gauss–Seidel (from the newest
//! values, as the thesis describes Goral's iteration), and Cohen, Chen, Wallace and
//! Greenberg's progressive refinement (1988): the patch with the most unshot power
//! `ΔBᵢ Aᵢ` shoots it to every patch j, `ΔBⱼ += ρⱼ Fⱼᵢ ΔBᵢ = ρⱼ Fᵢⱼ (Aᵢ/Aⱼ) ΔBᵢ`, until
//! the unshot power falls under a threshold. Its ambient term, the unshot power spread
//! over the scene and reflected, `ρᵢ · (Σ ΔBⱼ Aⱼ / Σ Aⱼ) / (1 − ρ̄)`, makes the early
//! steps displayable.

use super::patch::Patch;
use crate::Rgb;

/// Jacobi sweeps until no Bᵢ changes by more than `tolerance` (or `max_sweeps`).
pub fn jacobi(patches: &[Patch], f: &[Vec<f64>], tolerance: f64, max_sweeps: usize) -> Vec<Rgb> {
    let mut b: Vec<Rgb> = patches.iter().map(|p| p.emission).collect();
    for _ in 0..max_sweeps {
        let next: Vec<Rgb> = (0..patches.len()).map(|i| gather(patches, f, &b, i)).collect();
        let change = change(&b, &next);
        b = next;
        if change <= tolerance {
            break;
        }
    }
    b
}

/// Gauss–Seidel sweeps (each Bᵢ from the values already updated in this sweep) until no
/// Bᵢ changes by more than `tolerance` (or `max_sweeps`).
pub fn gauss_seidel(
    patches: &[Patch],
    f: &[Vec<f64>],
    tolerance: f64,
    max_sweeps: usize,
) -> Vec<Rgb> {
    let mut b: Vec<Rgb> = patches.iter().map(|p| p.emission).collect();
    for _ in 0..max_sweeps {
        let mut change = 0.0f64;
        for i in 0..patches.len() {
            let new = gather(patches, f, &b, i);
            change = change.max((new - b[i]).abs().max_element());
            b[i] = new;
        }
        if change <= tolerance {
            break;
        }
    }
    b
}

/// `Eᵢ + ρᵢ Σⱼ Fᵢⱼ Bⱼ`.
fn gather(patches: &[Patch], f: &[Vec<f64>], b: &[Rgb], i: usize) -> Rgb {
    let sum: Rgb = f[i].iter().zip(b).map(|(&fij, &bj)| bj * fij).sum();
    patches[i].emission + patches[i].reflectance * sum
}

fn change(a: &[Rgb], b: &[Rgb]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (*x - *y).abs().max_element()).fold(0.0, f64::max)
}

/// The state of a progressive-refinement solution.
///
/// Only the rows of the patches that shoot are ever needed, so they come from a function
/// (a hemicube at the shooter, as in the paper) and are kept once computed: a scene of
/// many patches never holds the whole matrix.
pub struct Progressive<'a> {
    patches: &'a [Patch],
    rows: Box<dyn Fn(usize) -> Vec<f64> + 'a>,
    cache: std::collections::HashMap<usize, Vec<(u32, f64)>>,
    /// The radiosity so far.
    pub b: Vec<Rgb>,
    /// The radiosity received but not yet shot.
    pub unshot: Vec<Rgb>,
    /// Shots taken.
    pub shots: usize,
}

impl<'a> Progressive<'a> {
    /// Starts with every patch's emission unshot, the rows taken from the matrix `f`.
    pub fn new(patches: &'a [Patch], f: &'a [Vec<f64>]) -> Progressive<'a> {
        Progressive::with_rows(patches, Box::new(move |i| f[i].clone()))
    }

    /// Starts with every patch's emission unshot; `rows(i)` is row i of the matrix.
    pub fn with_rows(
        patches: &'a [Patch],
        rows: Box<dyn Fn(usize) -> Vec<f64> + 'a>,
    ) -> Progressive<'a> {
        let e: Vec<Rgb> = patches.iter().map(|p| p.emission).collect();
        Progressive {
            patches,
            rows,
            cache: std::collections::HashMap::new(),
            b: e.clone(),
            unshot: e,
            shots: 0,
        }
    }

    /// Adds radiosity `db` that patch `j` received from outside the patches (a point
    /// lamp's first shot): it shows, and it will be shot on.
    pub fn receive(&mut self, j: usize, db: Rgb) {
        self.b[j] += db;
        self.unshot[j] += db;
    }

    /// The unshot power `Σ ΔBᵢ Aᵢ`, summed over the channels.
    pub fn unshot_power(&self) -> f64 {
        self.unshot.iter().zip(self.patches).map(|(u, p)| u.element_sum() * p.area()).sum()
    }

    /// Shoots the patch with the most unshot power (the first of equals); returns its
    /// index, or `None` when nothing is left to shoot.
    pub fn step(&mut self) -> Option<usize> {
        let power = |k: usize| self.unshot[k].element_sum() * self.patches[k].area();
        let i = (0..self.patches.len()).filter(|&k| power(k) > 0.0).fold(
            None,
            |best: Option<usize>, k| match best {
                Some(b) if power(b) >= power(k) => Some(b),
                _ => Some(k),
            },
        )?;
        let shot = self.unshot[i];
        self.unshot[i] = Rgb::ZERO;
        let ai = self.patches[i].area();
        let rows = &self.rows;
        let row = self.cache.entry(i).or_insert_with(|| {
            rows(i)
                .into_iter()
                .enumerate()
                .filter(|&(j, f)| f != 0.0 && j != i)
                .map(|(j, f)| (j as u32, f))
                .collect()
        });
        for &(j, fij) in row.iter() {
            let pj = &self.patches[j as usize];
            let db = pj.reflectance * shot * (fij * ai / pj.area());
            self.b[j as usize] += db;
            self.unshot[j as usize] += db;
        }
        self.shots += 1;
        Some(i)
    }

    /// Shoots until the unshot power is at most `threshold` times the emitted power, or
    /// `max_shots` shots; returns the unshot power after each shot.
    pub fn run(&mut self, threshold: f64, max_shots: usize) -> Vec<f64> {
        let emitted: f64 =
            self.patches.iter().map(|p| p.emission.element_sum() * p.area()).sum::<f64>();
        let mut trace = Vec::new();
        while trace.len() < max_shots && self.unshot_power() > threshold * emitted {
            if self.step().is_none() {
                break;
            }
            trace.push(self.unshot_power());
        }
        trace
    }

    /// The radiosity to display: what has arrived plus the ambient term, each patch's
    /// reflectance times the unshot power spread evenly and reflected without end,
    /// `(Σ ΔBⱼ Aⱼ / Σ Aⱼ) / (1 − ρ̄)` with ρ̄ the area-weighted mean reflectance.
    pub fn with_ambient(&self) -> Vec<Rgb> {
        let area: f64 = self.patches.iter().map(Patch::area).sum();
        if area == 0.0 {
            return self.b.clone();
        }
        let unshot: Rgb =
            self.unshot.iter().zip(self.patches).map(|(u, p)| *u * p.area()).sum::<Rgb>() / area;
        let rho: Rgb = self.patches.iter().map(|p| p.reflectance * p.area()).sum::<Rgb>() / area;
        let ambient = unshot / (Rgb::ONE - rho).max(Rgb::splat(1e-12));
        self.b.iter().zip(self.patches).map(|(b, p)| *b + p.reflectance * ambient).collect()
    }
}
