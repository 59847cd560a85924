//! The `ivisnav` command's exit codes: one meaning each, for every
//! subcommand (docs/verification.md, "Exit codes").

use std::process::ExitCode;

/// How a subcommand ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Exit {
    /// 0: it ran and everything it checked held.
    Ok,
    /// 1: it could not run: bad arguments or input (the message names the
    /// file, line and column, or the value), a missing tool, an unwritable
    /// output.
    Error,
    /// 2: `solve` estimated every sample, and some came back flagged
    /// (`singular`, `overflow`, `breakdown`); every row is written all the
    /// same.
    Flagged,
    /// 3: the core disagreed with the bit-true model, or a campaign or
    /// regression found a failure (saved for replay where the command saves
    /// them).
    Mismatch,
    /// 4: `synth --check-only` found a latch or a combinational loop.
    Structure,
    /// 5: `formal` proved the properties but did not reach every cover
    /// point.
    NotCovered,
    /// 6: `synth --timing` estimated a path over the logic budget.
    OverBudget,
}

impl Exit {
    /// The process exit status.
    pub const fn code(self) -> u8 {
        match self {
            Exit::Ok => 0,
            Exit::Error => 1,
            Exit::Flagged => 2,
            Exit::Mismatch => 3,
            Exit::Structure => 4,
            Exit::NotCovered => 5,
            Exit::OverBudget => 6,
        }
    }
}

impl From<Exit> for ExitCode {
    fn from(e: Exit) -> ExitCode {
        ExitCode::from(e.code())
    }
}

/// Prints `ivisnav: error: {msg}` on stderr and returns exit 1
/// ([`Exit::Error`]): how a subcommand that could not run ends.
pub fn fail(msg: impl std::fmt::Display) -> ExitCode {
    eprintln!("ivisnav: error: {msg}");
    ExitCode::from(Exit::Error)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_distinct_and_ok_is_zero() {
        let all = [
            Exit::Ok,
            Exit::Error,
            Exit::Flagged,
            Exit::Mismatch,
            Exit::Structure,
            Exit::NotCovered,
            Exit::OverBudget,
        ];
        for (i, a) in all.iter().enumerate() {
            assert_eq!(usize::from(a.code()), i);
        }
        assert_eq!(Exit::Ok.code(), 0);
    }
}
