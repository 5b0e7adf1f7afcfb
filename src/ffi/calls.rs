//! A function's place in the call sequence of its FMI version: its name, its interface, and
//! the set of the instance's modes it may be called in, one bit per mode (as the
//! Reference-FMUs' masks). Each version writes its own table in its own states' names
//! (`fmi2/calls.rs`, `fmi3/calls.rs`); the guard asks [`Function::check`] before any body runs.

use crate::instance::modes::{Interface, Mode};
use crate::instance::refusal::{CallResult, Refusal};

/// The bit of `mode` in a function's set of allowed modes.
pub const fn bit(mode: Mode) -> u16 {
    1 << mode.code()
}

/// One row of a version's table.
pub struct Function {
    /// The C name, which goes in front of every message of the call.
    pub name: &'static str,
    /// The interface the function belongs to; `None` for those both interfaces have.
    pub interface: Option<Interface>,
    /// The modes it may be called in, as [`bit`]s.
    pub allowed: u16,
    /// The version's name of a mode (FMI 3.0's Step Mode is FMI 2.0's StepComplete).
    pub state_name: fn(Mode) -> &'static str,
}

impl Function {
    /// The row of a function both interfaces have, in a version's names of the states.
    pub const fn common(
        name: &'static str,
        allowed: u16,
        state_name: fn(Mode) -> &'static str,
    ) -> Self {
        Self {
            name,
            interface: None,
            allowed,
            state_name,
        }
    }

    /// The same row for a function of one interface only.
    pub const fn only_for(self, interface: Interface) -> Self {
        Self {
            interface: Some(interface),
            ..self
        }
    }

    /// Whether the function may be called now on an instance of `interface` in `mode`; if not,
    /// a refusal naming the other interface, or the state in the version's own words.
    #[inline]
    pub fn check(&self, interface: Interface, mode: Mode) -> CallResult<()> {
        if let Some(own) = self.interface
            && own != interface
        {
            return Err(Refusal::OtherInterface {
                call: own,
                instance: interface,
            });
        }
        if self.allows(mode) {
            Ok(())
        } else {
            Err(Refusal::OutOfSequence {
                state: (self.state_name)(mode),
            })
        }
    }

    #[inline]
    pub fn allows(&self, mode: Mode) -> bool {
        self.allowed & bit(mode) != 0
    }
}

/// Asserts that each row of `table` allows exactly the states its entry in `listed` names, one
/// letter a state (I Instantiated, N InitializationMode, S StepComplete or Step Mode, E
/// EventMode, C ContinuousTimeMode, T Terminated, R Error; F, Fatal, is in no list), and that
/// `listed` names every row of the table once: both versions' tables are read so against their
/// standard's, apart from the tables' short forms (RUNNING, ALIVE, READABLE...).
#[cfg(test)]
pub fn assert_rows_allow_exactly(listed: &[(&Function, &str)], table: &[&Function]) {
    let letter = |mode: Mode| match mode {
        Mode::Instantiated => 'I',
        Mode::InitializationMode => 'N',
        Mode::StepComplete => 'S',
        Mode::EventMode => 'E',
        Mode::ContinuousTimeMode => 'C',
        Mode::Terminated => 'T',
        Mode::Error => 'R',
        Mode::Fatal => 'F',
    };
    for (row, states) in listed {
        for mode in Mode::ALL {
            let expected = states.contains(letter(mode));
            assert_eq!(row.allows(mode), expected, "{} in {mode}", row.name);
        }
    }
    let mut listed_names: Vec<&str> = listed.iter().map(|(row, _)| row.name).collect();
    let mut table_names: Vec<&str> = table.iter().map(|row| row.name).collect();
    listed_names.sort_unstable();
    table_names.sort_unstable();
    assert_eq!(listed_names, table_names, "the listed rows are the table's");
}
