//! The two state machines of the full top (`ivisnav_top`), their legal
//! transitions as the RTL defines them, and a per-cycle recorder.
//!
//! - [`SEQUENCER`]: the datapath sequencer, `rtl/core/core_sequencer.v`
//!   (`state`, the `S_*` encodings), seen on the top's debug port `o_state`;
//! - [`REGS`]: the register block's IDLE/SEND_DATA/COMPUTE/DONE FSM of
//!   `rtl/core/ivisnav_regs.v` (`state`, the `ST_*` encodings), seen on the
//!   top's debug port `o_regs_state` (the value STATUS[1:0] reads).
//!
//! Each FSM lists its *sequencer arcs* (transitions between distinct states
//! that its next-state logic takes in normal operation) and its *reset arcs*
//! (a state left for IDLE only by a reset: ARESETN low, or SOFT_RESET).
//! An arc that both can take (the sequencer's OUT -> IDLE, the register
//! block's DONE -> IDLE, also taken by CLEAR) is listed once, as a
//! sequencer arc. Both state encodings are generated into the RTL from the
//! model crate (`core_model::SEQUENCER_STATES`, `regs::State`). The arc
//! lists are checked against the RTL's behaviour, not its text: the
//! regression of `ivisnav coverage` (harness/cli/tests/coverage.rs) must
//! take every listed arc and no unlisted one, so an arc dropped from the
//! RTL, or one added to it and taken, fails it; an arc never taken shows
//! among the report's uncovered branch points.
//!
//! [`Recorder`] is fed the state after every clock edge (through the AXI
//! master's cycle hook) and counts cycles per state and taken arcs;
//! [`FsmCoverage`] compares that with the legal lists.

use std::collections::BTreeMap;

/// One transition between distinct states.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Arc {
    /// State code before the edge.
    pub from: u8,
    /// State code after the edge.
    pub to: u8,
    /// What takes it (from the RTL).
    pub cause: &'static str,
}

/// A state machine of the top.
#[derive(Debug, Clone, Copy)]
pub struct Fsm {
    /// Short name for reports.
    pub name: &'static str,
    /// Where it lives.
    pub rtl: &'static str,
    /// The debug port of `ivisnav_top` that shows its state register.
    pub port: &'static str,
    /// State names by code (index = encoding).
    pub states: &'static [&'static str],
    /// Arcs of the next-state logic.
    pub arcs: &'static [Arc],
    /// Arcs taken only by a reset (ARESETN or SOFT_RESET).
    pub reset_arcs: &'static [Arc],
}

const fn arc(from: u8, to: u8, cause: &'static str) -> Arc {
    Arc { from, to, cause }
}

/// The datapath sequencer of `ivisnav_core` (`S_IDLE` = 0 ... `S_OUT` = 9,
/// `S_CERT` = 10, `S_NCP` = 11).
pub const SEQUENCER: Fsm = Fsm {
    name: "datapath sequencer",
    rtl: "rtl/core/core_sequencer.v",
    port: "o_state",
    states: &ivisnav_model::core_model::SEQUENCER_STATES,
    arcs: &[
        arc(0, 1, "start pulse"),
        arc(1, 2, "last row of G captured"),
        arc(
            2,
            3,
            "last row of [A | b] captured (INV running since A's first load)",
        ),
        arc(
            3,
            9,
            "INV done, a pivot or q_j not positive, or P not finite: UNCERT without CERT (a breakdown)",
        ),
        arc(
            3,
            4,
            "INV done, every pivot and variance test passed: pass 0; or one failed: the Newton step's first seed pass",
        ),
        arc(
            10,
            4,
            "certified: pass 0; not certified: the rank proof's seed pass",
        ),
        arc(4, 5, "residual formed"),
        arc(
            4,
            9,
            "the step just applied converged (from pass ITERS - 1 on): the run ends",
        ),
        arc(5, 6, "residual in block fixed point"),
        arc(6, 7, "correction P r summed on the array"),
        arc(7, 8, "6th correction shifted into the x format"),
        arc(
            8,
            9,
            "step refused (ILL_COND), the pass limit's pass applied, or the rank proof's test pass proved rank deficiency (SINGULAR)",
        ),
        arc(
            8,
            4,
            "step applied, next pass (its residual already started); the rank proof's test pass, or UNCERT and pass 0; a Newton column's b = 0 pass, the next column's seed pass",
        ),
        arc(8, 11, "the Newton step's last column: P' to P_fx"),
        arc(11, 10, "P' written (when usable): the certificate"),
        arc(9, 0, "x converted: done pulse"),
    ],
    // i_reset (ARESETN low, or the cycle after SOFT_RESET) from any state
    reset_arcs: &[
        arc(1, 0, "reset"),
        arc(2, 0, "reset"),
        arc(3, 0, "reset"),
        arc(4, 0, "reset"),
        arc(5, 0, "reset"),
        arc(6, 0, "reset"),
        arc(7, 0, "reset"),
        arc(8, 0, "reset"),
        arc(10, 0, "reset"),
        arc(11, 0, "reset"),
    ],
};

/// The control FSM of `ivisnav_regs` (`ST_IDLE` = 0 ... `ST_DONE` = 3).
///
/// Its next-state logic (the `state` always block): `clr` (ARESETN low or
/// SOFT_RESET) -> IDLE; in COMPUTE, `i_core_done` -> DONE; otherwise an
/// accepted START -> COMPUTE, else a stored input write -> SEND_DATA, else
/// CLEAR in DONE -> IDLE.
pub const REGS: Fsm = Fsm {
    name: "register block",
    rtl: "rtl/core/ivisnav_regs.v",
    port: "o_regs_state",
    states: &["IDLE", "SEND_DATA", "COMPUTE", "DONE"],
    arcs: &[
        arc(0, 1, "input write"),
        arc(0, 2, "START"),
        arc(1, 2, "START"),
        arc(2, 3, "datapath done"),
        arc(3, 0, "CLEAR (or reset)"),
        arc(3, 1, "input write"),
        arc(3, 2, "START"),
    ],
    reset_arcs: &[arc(1, 0, "reset"), arc(2, 0, "reset")],
};

/// Both FSMs of the top.
pub const ALL: [Fsm; 2] = [SEQUENCER, REGS];

impl Fsm {
    /// The name of a state code (`?N` for a code with no state).
    pub fn state_name(&self, code: u8) -> String {
        self.states
            .get(usize::from(code))
            .map(|s| s.to_string())
            .unwrap_or_else(|| format!("?{code}"))
    }

    /// True if `from -> to` is a listed arc (sequencer or reset).
    pub fn is_legal(&self, from: u8, to: u8) -> bool {
        self.arcs
            .iter()
            .chain(self.reset_arcs)
            .any(|a| a.from == from && a.to == to)
    }

    fn arc_name(&self, from: u8, to: u8) -> String {
        format!("{} -> {}", self.state_name(from), self.state_name(to))
    }
}

/// Cycles per state and taken arcs of one FSM, fed once per clock edge.
#[derive(Debug, Clone, Default)]
pub struct Recorder {
    prev: Option<u8>,
    /// Cycles seen in each state code (after the edge).
    pub cycles: BTreeMap<u8, u64>,
    /// Times each arc `(from, to)`, `from != to`, was taken.
    pub arcs: BTreeMap<(u8, u8), u64>,
    /// `(edge, from, to)` of every change, when logging is on.
    pub log: Option<Vec<(u64, u8, u8)>>,
}

impl Recorder {
    /// A recorder that only counts.
    pub fn new() -> Recorder {
        Recorder::default()
    }

    /// A recorder that also keeps every change with its edge index.
    pub fn with_log() -> Recorder {
        Recorder {
            log: Some(Vec::new()),
            ..Recorder::default()
        }
    }

    /// The state after edge `edge` is `state`.
    pub fn sample(&mut self, edge: u64, state: u8) {
        *self.cycles.entry(state).or_insert(0) += 1;
        if let Some(p) = self.prev {
            if p != state {
                *self.arcs.entry((p, state)).or_insert(0) += 1;
                if let Some(log) = self.log.as_mut() {
                    log.push((edge, p, state));
                }
            }
        }
        self.prev = Some(state);
    }

    /// The last state seen.
    pub fn current(&self) -> Option<u8> {
        self.prev
    }
}

/// An FSM's recorder compared with its legal lists.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FsmCoverage {
    /// FSM name.
    pub name: &'static str,
    /// RTL file.
    pub rtl: &'static str,
    /// Debug port.
    pub port: &'static str,
    /// States visited, of all states.
    pub states_hit: usize,
    /// Number of states.
    pub states_total: usize,
    /// States never visited.
    pub states_missed: Vec<String>,
    /// Sequencer arcs taken.
    pub arcs_hit: usize,
    /// Number of sequencer arcs.
    pub arcs_total: usize,
    /// Sequencer arcs never taken (`A -> B (cause)`).
    pub arcs_missed: Vec<String>,
    /// Reset arcs taken.
    pub reset_hit: usize,
    /// Number of reset arcs.
    pub reset_total: usize,
    /// Reset arcs never taken.
    pub reset_missed: Vec<String>,
    /// Arcs seen that the RTL does not have (a design or sampling error).
    pub unexpected: Vec<String>,
}

impl FsmCoverage {
    /// Compares what `rec` saw with `fsm`'s lists.
    pub fn of(fsm: &Fsm, rec: &Recorder) -> FsmCoverage {
        let states_missed: Vec<String> = (0..fsm.states.len())
            .filter(|&c| !rec.cycles.contains_key(&(c as u8)))
            .map(|c| fsm.states[c].to_string())
            .collect();
        let missed = |list: &[Arc]| -> Vec<String> {
            list.iter()
                .filter(|a| !rec.arcs.contains_key(&(a.from, a.to)))
                .map(|a| format!("{} ({})", fsm.arc_name(a.from, a.to), a.cause))
                .collect()
        };
        let arcs_missed = missed(fsm.arcs);
        let reset_missed = missed(fsm.reset_arcs);
        let mut unexpected: Vec<String> = rec
            .arcs
            .iter()
            .filter(|((f, t), _)| !fsm.is_legal(*f, *t))
            .map(|((f, t), n)| format!("{} ({n} times)", fsm.arc_name(*f, *t)))
            .collect();
        unexpected.extend(
            rec.cycles
                .keys()
                .filter(|&&c| usize::from(c) >= fsm.states.len())
                .map(|c| format!("state code {c} (no such state)")),
        );
        FsmCoverage {
            name: fsm.name,
            rtl: fsm.rtl,
            port: fsm.port,
            states_hit: fsm.states.len() - states_missed.len(),
            states_total: fsm.states.len(),
            states_missed,
            arcs_hit: fsm.arcs.len() - arcs_missed.len(),
            arcs_total: fsm.arcs.len(),
            arcs_missed,
            reset_hit: fsm.reset_arcs.len() - reset_missed.len(),
            reset_total: fsm.reset_arcs.len(),
            reset_missed,
            unexpected,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn encodings_match_the_rtl() {
        // the sequencer's S_* codes are generated from the same list
        // (rtl/core/core_states.vh)
        assert_eq!(SEQUENCER.states.len(), 12);
        assert_eq!(SEQUENCER.state_name(9), "OUT");
        assert_eq!(SEQUENCER.state_name(10), "CERT");
        assert_eq!(SEQUENCER.state_name(11), "NCP");
        // the register block's ST_* codes are generated from regs::State
        // (rtl/core/ivisnav_regmap.vh)
        use ivisnav_model::regs::State;
        for (name, st) in [
            ("IDLE", State::Idle),
            ("SEND_DATA", State::SendData),
            ("COMPUTE", State::Compute),
            ("DONE", State::Done),
        ] {
            assert_eq!(REGS.state_name(st.code() as u8), name);
        }
        assert_eq!(REGS.states.len(), 4);
    }

    #[test]
    fn recorder_counts_and_coverage_reports_missed_and_unexpected() {
        let mut r = Recorder::with_log();
        for (e, s) in [0u8, 0, 1, 2, 2, 3, 0, 3].iter().enumerate() {
            r.sample(e as u64, *s);
        }
        assert_eq!(r.cycles.get(&2), Some(&2));
        assert_eq!(r.arcs.get(&(3, 0)), Some(&1));
        assert_eq!(r.log.as_ref().map(Vec::len), Some(5));
        let c = FsmCoverage::of(&REGS, &r);
        assert_eq!((c.states_hit, c.states_total), (4, 4));
        // taken: 0->1, 1->2, 2->3, 3->0, 0->3 (not legal)
        assert_eq!((c.arcs_hit, c.arcs_total), (4, 7));
        assert_eq!(c.unexpected, vec!["IDLE -> DONE (1 times)".to_string()]);
        assert_eq!(c.reset_hit, 0);
        assert!(c
            .arcs_missed
            .iter()
            .any(|m| m.starts_with("IDLE -> COMPUTE")));
    }
}
