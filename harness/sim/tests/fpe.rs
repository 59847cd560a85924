//! The binary32 engine (`rtl/core/fpe.v` running `fpe_rom.v`) against the
//! bit-true model: the LDL^T inverse of
//! `ivisnav_model::core_model`, bit for bit, on random symmetric matrices
//! (well conditioned, ill conditioned up to cond ~1e9, indefinite, singular),
//! plus the run length in cycles, and the factor M = L^-1 that INV keeps in
//! its registers; and, on the `fpe_mc_tb` top, core_m_fixed's M_fx (M's
//! block fixed point read from those registers) against
//! `core_model::two_level::m_fixed`.

// Index loops below mirror the matrix formulas.
#![allow(clippy::needless_range_loop)]

use ivisnav_model::core_model::{self, tri_index};
use ivisnav_model::fpe::{self, layout};
use ivisnav_sim::{Model, ModelOptions, Port};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

struct Fpe {
    m: Model,
    start: Port,
    prog: Port,
    busy: Port,
    done: Port,
    singular: Port,
    nonpos: Port,
    wr_en: Port,
    wr_addr: Port,
    wr_data: Port,
    rd_addr: Port,
    rd_data: Port,
}

impl Fpe {
    fn new() -> Fpe {
        Fpe::on("fpe")
    }

    /// The engine's ports on the top `top` (`fpe`, or `fpe_mc_tb`, which
    /// passes them through).
    fn on(top: &str) -> Fpe {
        let opts = ModelOptions {
            clock: "i_clk".into(),
            waves: std::env::var_os("IVISNAV_WAVES").map(Into::into),
            ..ModelOptions::default()
        };
        let m = Model::with_options(top, &opts).expect("engine model");
        let p = |n: &str| m.port(n).expect(n);
        let mut f = Fpe {
            start: p("i_start"),
            prog: p("i_prog"),
            busy: p("o_busy"),
            done: p("o_done"),
            singular: p("o_singular"),
            nonpos: p("o_nonpos"),
            wr_en: p("i_wr_en"),
            wr_addr: p("i_wr_addr"),
            wr_data: p("i_wr_data"),
            rd_addr: p("i_rd_addr"),
            rd_data: p("o_rd_data"),
            m,
        };
        let rst = f.m.input("i_reset").expect("i_reset");
        f.m.set(rst, 1);
        f.m.ticks(2).expect("reset");
        f.m.set(rst, 0);
        f
    }

    fn write(&mut self, reg: usize, v: u32) {
        self.m.set(self.wr_en, 1);
        self.m.set(self.wr_addr, reg as u64);
        self.m.set(self.wr_data, u64::from(v));
        self.m.tick().expect("tick");
        self.m.set(self.wr_en, 0);
    }

    fn read(&mut self, reg: usize) -> u32 {
        self.m.set(self.rd_addr, reg as u64);
        self.m.eval().expect("eval");
        self.m.get(self.rd_data) as u32
    }

    /// Runs the program at `start`; returns (cycles from start to done,
    /// the compares' verdict: o_singular, o_nonpos).
    fn run(&mut self, start: usize) -> (u64, core_model::Verdict) {
        self.m.set(self.prog, start as u64);
        self.m.set(self.start, 1);
        self.m.tick().expect("tick");
        self.m.set(self.start, 0);
        let mut n = 1;
        while self.m.get(self.done) == 0 {
            self.m.tick().expect("tick");
            n += 1;
            assert!(n < 10_000, "engine never finished");
        }
        assert_eq!(self.m.get(self.busy), 0);
        let verdict = core_model::Verdict {
            singular: self.m.get(self.singular) != 0,
            nonpositive: self.m.get(self.nonpos) != 0,
        };
        (n, verdict)
    }
}

fn random_symmetric(rng: &mut ChaCha8Rng, kind: usize) -> [[u32; 6]; 6] {
    let mut q = [[0f64; 6]; 6];
    // random orthogonal-ish basis via Gram-Schmidt
    for i in 0..6 {
        for j in 0..6 {
            q[i][j] = rng.gen_range(-1.0..1.0);
        }
        for k in 0..i {
            let d: f64 = (0..6).map(|t| q[i][t] * q[k][t]).sum();
            for t in 0..6 {
                q[i][t] -= d * q[k][t];
            }
        }
        let n: f64 = (0..6).map(|t| q[i][t] * q[i][t]).sum::<f64>().sqrt();
        for t in 0..6 {
            q[i][t] /= n;
        }
    }
    let lcond: f64 = rng.gen_range(0.0..9.0);
    let mut lam: [f64; 6] = core::array::from_fn(|i| 10f64.powf(-lcond * i as f64 / 5.0));
    match kind {
        1 => lam[rng.gen_range(0..6)] = 0.0,   // singular
        2 => lam[rng.gen_range(0..6)] *= -1.0, // indefinite
        _ => {}
    }
    let scale = 10f64.powf(rng.gen_range(-3.0..3.0));
    let mut a = [[0u32; 6]; 6];
    for i in 0..6 {
        for j in 0..=i {
            let v: f64 = (0..6).map(|k| q[k][i] * lam[k] * q[k][j]).sum::<f64>() * scale;
            a[i][j] = (v as f32).to_bits();
            a[j][i] = a[i][j];
        }
    }
    a
}

#[test]
fn engine_matches_model() {
    let progs = fpe::programs().expect("schedule");
    let inv_len = progs[0].len() as u64;
    let mut f = Fpe::new();
    let mut rng = ChaCha8Rng::seed_from_u64(0x0F9E);
    let cases = 300;
    let (mut singulars, mut nonpos) = (0, 0);
    for case in 0..cases {
        let a = random_symmetric(&mut rng, case % 5);
        for i in 0..6 {
            for j in 0..=i {
                f.write(layout::A + tri_index(j, i), a[i][j]);
            }
        }
        let (cycles, sing) = f.run(0);
        assert_eq!(
            cycles,
            inv_len + 2,
            "INV run length (start edge to done, inclusive)"
        );
        let (pm, sing_model) = core_model::ldl_inverse(&a);
        assert_eq!(sing, sing_model, "case {case}: the compares' flags");
        singulars += usize::from(sing.singular);
        nonpos += usize::from(sing.nonpositive);
        for (k, want) in pm.iter().enumerate() {
            let got = f.read(layout::P + k);
            assert_eq!(
                got, *want,
                "case {case}: P[{k}] rtl {got:08x} model {want:08x}"
            );
        }
        // M = L^-1, kept in its registers to INV's end (fpe::m_reg), in
        // the program's sign (fpe::m_negated)
        let fac = core_model::ldl_factors(&a, fpe::PIVOT_REL);
        for i in 1..6 {
            for j in 0..i {
                let want = fac.m[i][j] ^ if fpe::m_negated(i, j) { 0x8000_0000 } else { 0 };
                let got = f.read(fpe::m_reg(i, j));
                assert_eq!(
                    got, want,
                    "case {case}: m_{i}{j} rtl {got:08x} model {want:08x}"
                );
            }
        }
    }
    eprintln!(
        "fpe: {cases} matrices ({singulars} flagged singular, {nonpos} with a pivot not positive), INV {} cycles",
        inv_len + 2
    );
    assert!(singulars > 0 && singulars < cases, "flag coverage");
    assert!(nonpos > 0 && nonpos < singulars, "o_nonpos coverage");
}

/// core_m_fixed (MC) after INV, on `fpe_mc_tb`: M_fx and q_M equal
/// `two_level::m_fixed` of the model's factors, word for word (M^T's upper
/// triangle, the diagonal 2^(8 q_M)), or the non-finite flag where the
/// model has no M_fx (A = 0 among them); and MC takes 15 + 21 reads and
/// fp2fix's 3 cycles.
#[test]
fn m_fixed_matches_model() {
    use ivisnav_model::core_model::two_level;
    let mut f = Fpe::on("fpe_mc_tb");
    let p = |n: &str| f.m.port(n).expect(n);
    let (go, done, flat, q_m, nonfinite) = (
        p("i_mc_go"),
        p("o_mc_done"),
        p("o_mfx_flat"),
        p("o_q_m"),
        p("o_m_nonfinite"),
    );
    let xfmt = core_model::CoreParams::default().x_fmt();
    let mut rng = ChaCha8Rng::seed_from_u64(0x0F9E);
    let (cases, mut checked, mut unusable) = (301, 0, 0);
    for case in 0..cases {
        // the last case: A = 0, whose first pivot's reciprocal is
        // infinite, so M is not finite
        let a = if case + 1 == cases {
            [[0u32; 6]; 6]
        } else {
            random_symmetric(&mut rng, case % 5)
        };
        for i in 0..6 {
            for j in 0..=i {
                f.write(layout::A + tri_index(j, i), a[i][j]);
            }
        }
        f.run(0);
        f.m.set(go, 1);
        f.m.tick().expect("tick");
        f.m.set(go, 0);
        let mut n = 1;
        while f.m.get(done) == 0 {
            f.m.tick().expect("tick");
            n += 1;
            assert!(n < 100, "case {case}: MC never finished");
        }
        assert_eq!(
            n,
            15 + 21 + 3 + 1,
            "case {case}: MC's cycles (go to done, inclusive)"
        );
        let fac = core_model::ldl_factors(&a, fpe::PIVOT_REL);
        match two_level::m_fixed(&fac, xfmt) {
            None => {
                assert_eq!(f.m.get(nonfinite), 1, "case {case}: M not finite");
                unusable += 1;
            }
            Some((q, m)) => {
                assert_eq!(f.m.get(nonfinite), 0, "case {case}: M finite");
                let got_q = (f.m.get(q_m) as i64) << 54 >> 54;
                assert_eq!(got_q, i64::from(q), "case {case}: q_M");
                let words = f.m.get_wide(flat);
                for i in 0..6 {
                    for j in 0..=i {
                        let k = tri_index(j, i);
                        let lo = 48 * k;
                        let mut v: u64 = 0;
                        for b in 0..48 {
                            let bit = (words[(lo + b) / 32] >> ((lo + b) % 32)) & 1;
                            v |= u64::from(bit) << b;
                        }
                        let got = i128::from(((v << 16) as i64) >> 16);
                        assert_eq!(got, m[i][j], "case {case}: M_fx[{i}][{j}] (word {k})");
                    }
                }
                checked += 1;
            }
        }
    }
    eprintln!("core_m_fixed: {checked} of {cases} M_fx checked, {unusable} with M not finite");
    assert!(checked > 200, "only {checked} checked");
    assert!(unusable >= 1, "the non-finite flag never raised");
}
