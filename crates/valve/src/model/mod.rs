//! The published data-driven stiction models: pure, safe Rust with no FFI.
//!
//! Each model is a sampled map from the controller output OP (u) to the stem position MV (x),
//! both in % of travel, in its own file behind [`StictionModel`]. [`Valve`] picks one at run time.

pub mod choudhury;
pub mod he;
pub mod kano;
pub mod revised;
pub mod two_layer;

use std::fmt;

/// Friction parameters, valid by construction: `fs >= 0`, `|fd| <= fs`, both finite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Friction {
    fs: f64,
    fd: f64,
}

/// Why a pair of friction parameters is not a valve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FrictionError {
    NotFinite { fs: f64, fd: f64 },
    NegativeStatic { fs: f64 },
    DynamicExceedsStatic { fs: f64, fd: f64 },
}

impl fmt::Display for FrictionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::NotFinite { fs, fd } => {
                write!(f, "fs = {fs} and fd = {fd} must both be finite numbers")
            }
            Self::NegativeStatic { fs } => {
                write!(
                    f,
                    "fs = {fs} is negative; the static friction band must be >= 0"
                )
            }
            Self::DynamicExceedsStatic { fs, fd } => write!(
                f,
                "|fd| = {} exceeds fs = {fs}; a valve needs |fd| <= fs",
                fd.abs()
            ),
        }
    }
}

impl Friction {
    pub fn new(fs: f64, fd: f64) -> Result<Self, FrictionError> {
        if !fs.is_finite() || !fd.is_finite() {
            Err(FrictionError::NotFinite { fs, fd })
        } else if fs < 0.0 {
            Err(FrictionError::NegativeStatic { fs })
        } else if fd.abs() > fs {
            Err(FrictionError::DynamicExceedsStatic { fs, fd })
        } else {
            Ok(Self { fs, fd })
        }
    }

    /// Static friction band: pent-up command needed to break away.
    pub fn fs(&self) -> f64 {
        self.fs
    }

    /// Dynamic friction band: how far a moving stem lags the command.
    pub fn fd(&self) -> f64 {
        self.fd
    }

    /// Deadband plus stickband, S = fs + fd.
    pub fn stickband(&self) -> f64 {
        self.fs + self.fd
    }

    /// Slip jump, J = fs - fd.
    pub fn slip_jump(&self) -> f64 {
        self.fs - self.fd
    }
}

/// What a valve reports after a sample: the stem position and whether it is sticking.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Output {
    pub mv: f64,
    pub stuck: bool,
}

/// One published model: its state between samples and its sampled map.
pub trait StictionModel: Clone + fmt::Debug + PartialEq {
    /// Number of f64 words in the model's saved state.
    const WORDS: usize;

    /// The valve at rest at the initial OP: MV = clamp(OP), stuck, no friction stored.
    fn at_rest(op: f64) -> Self;

    /// Takes one sample of OP and updates the state.
    fn sample(&mut self, friction: &Friction, op: f64) -> Output;

    /// What the valve reports now.
    fn output(&self) -> Output;

    /// The state as exactly [`Self::WORDS`] words, for saving.
    fn save(&self, words: &mut Vec<f64>);

    /// The state back from [`Self::save`]'s words; `None` when they are not a valid state.
    fn restore(words: &[f64]) -> Option<Self>;
}

/// The one list of models: code (the FMU's `model` parameter), variant, model type, name,
/// reference and a note on its behaviour. Everything else about the set of models (the
/// `ModelKind` and `Valve` enums, the parameter's range, the messages, the documentation) is
/// generated from it, so a sixth model is one entry here and its own file.
macro_rules! models {
    ($(($code:literal, $variant:ident, $model:ty, $name:literal, $reference:literal,
        $note:literal)),+ $(,)?) => {
        /// The `model` parameter's description: every code with its model's name.
        pub const MODEL_CHOICES: &str =
            concat!("Stiction model, by code:" $(, " ", $code, "=", $name)+);

        /// The selectable models, numbered as the FMU's `model` parameter.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum ModelKind {
            $($variant = $code),+
        }

        impl ModelKind {
            pub const ALL: &'static [ModelKind] = &[$(ModelKind::$variant),+];

            pub fn name(self) -> &'static str {
                match self {
                    $(Self::$variant => $name),+
                }
            }

            pub fn reference(self) -> &'static str {
                match self {
                    $(Self::$variant => $reference),+
                }
            }

            /// What the model is good for and how it differs, for the documentation.
            pub fn note(self) -> &'static str {
                match self {
                    $(Self::$variant => $note),+
                }
            }
        }

        /// A valve running one of the models, chosen at run time. An explicit tag, not one
        /// folded into a model's flags: each sample dispatches on it, and a plain byte is
        /// one load and a jump (measured: 6 instructions fewer a sample).
        #[derive(Clone, Debug, PartialEq)]
        #[repr(u8)]
        pub enum Valve {
            $($variant($model)),+
        }

        /// Runs `$body` with `$inner` bound to the inner model of any variant.
        macro_rules! with_model {
            ($valve:expr, $inner:ident => $body:expr) => {
                match $valve {
                    $(Valve::$variant($inner) => $body),+
                }
            };
        }

        impl Valve {
            pub fn at_rest(kind: ModelKind, op: f64) -> Self {
                match kind {
                    $(ModelKind::$variant => Self::$variant(StictionModel::at_rest(op))),+
                }
            }

            pub fn kind(&self) -> ModelKind {
                match self {
                    $(Self::$variant(_) => ModelKind::$variant),+
                }
            }

            pub fn restore(kind: ModelKind, words: &[f64]) -> Option<Self> {
                fn exact<M: StictionModel>(words: &[f64]) -> Option<M> {
                    if words.len() == M::WORDS {
                        M::restore(words)
                    } else {
                        None
                    }
                }
                Some(match kind {
                    $(ModelKind::$variant => Self::$variant(exact(words)?)),+
                })
            }
        }
    };
}

models! {
    (1, Revised, revised::Revised, "revised",
     "Li, Chen, Teo, Tan, Lee, Ind. Eng. Chem. Res. 2015, 54, 330-337",
     "The default. Breaks away when the pent-up command exceeds fs, jumps by J, follows OP fd behind, sticks whenever OP stops or reverses unless the reversal at once exceeds fs. Matches the physical expectation in all 15 ISA cases."),
    (2, TwoLayer, two_layer::TwoLayer, "twoLayer",
     "Chen, Tan, Huang, Ind. Eng. Chem. Res. 2008",
     "The model the 2015 paper revises: a slipping valve keeps slipping while the pent-up command exceeds |fd|, so a sudden reversal between fd and fs slips backwards."),
    (3, He, he::He, "he",
     "He, Wang, Pottmann, Qin, J. Process Control 2007",
     "One state (the residual command). No input saturation, as published: MV can leave 0-100 %. Restarts after every J on a slow ramp, drawing a staircase."),
    (4, Kano, kano::Kano, "kano",
     "Kano, Maruta, Kugemoto, Shimizu, IFAC DYCOPS 2004",
     "S and J form: remembers where it stopped; needs J to go on the same way and S to reverse."),
    (5, Choudhury, choudhury::Choudhury, "choudhury",
     "Choudhury, Jain, Shah, Control Eng. Practice 2008",
     "S and J form with a stick point x_ss: J when pushed on the way it went, fs when pushed the other way."),
}

impl ModelKind {
    pub fn from_code(code: i32) -> Option<Self> {
        Self::ALL.iter().copied().find(|kind| kind.code() == code)
    }

    /// The model of this name (the names of the `model` parameter's description).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.iter().copied().find(|kind| kind.name() == name)
    }

    pub fn code(self) -> i32 {
        self as i32
    }

    /// The smallest and largest code: the `model` parameter's min and max.
    pub fn code_range() -> (i32, i32) {
        let codes = Self::ALL.iter().map(|k| k.code());
        (codes.clone().min().unwrap_or(1), codes.max().unwrap_or(1))
    }

    /// "1 revised, 2 twoLayer, ...", for messages.
    pub fn listing() -> String {
        Self::ALL
            .iter()
            .map(|k| format!("{} {}", k.code(), k.name()))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

impl Valve {
    /// Samples every OP of `ops` in turn, appending each output: the model's own loop
    /// (monomorphised per model, so a long record runs at the model's speed).
    pub fn run(
        &mut self,
        friction: &Friction,
        ops: &[f64],
        mv: &mut Vec<f64>,
        stuck: &mut Vec<bool>,
    ) {
        fn each<M: StictionModel>(
            model: &mut M,
            friction: &Friction,
            ops: &[f64],
            mv: &mut Vec<f64>,
            stuck: &mut Vec<bool>,
        ) {
            for &op in ops {
                let out = model.sample(friction, op);
                mv.push(out.mv);
                stuck.push(out.stuck);
            }
        }
        with_model!(self, model => each(model, friction, ops, mv, stuck))
    }

    /// One sample: the default model inline, by one compare of the tag; the others out of line.
    #[inline]
    pub fn sample(&mut self, friction: &Friction, op: f64) -> Output {
        if let Self::Revised(model) = self {
            return model.sample(friction, op);
        }
        self.sample_other(friction, op)
    }

    #[inline(never)]
    fn sample_other(&mut self, friction: &Friction, op: f64) -> Output {
        with_model!(self, model => model.sample(friction, op))
    }

    pub fn output(&self) -> Output {
        with_model!(self, model => model.output())
    }

    pub fn save(&self, words: &mut Vec<f64>) {
        with_model!(self, model => model.save(words))
    }
}

/// Sign as -1, 0 or +1.
#[inline]
pub(crate) fn sgn(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Limits a position to the valve's travel, 0 to 100 %.
#[inline]
pub(crate) fn clamp_travel(v: f64) -> f64 {
    v.clamp(0.0, 100.0)
}

/// Saved-state helpers: booleans and directions are stored as exact small numbers.
pub(crate) fn flag_word(flag: bool) -> f64 {
    if flag { 1.0 } else { 0.0 }
}

pub(crate) fn word_flag(word: f64) -> Option<bool> {
    match word {
        0.0 => Some(false),
        1.0 => Some(true),
        _ => None,
    }
}

pub(crate) fn word_direction(word: f64) -> Option<f64> {
    (word == -1.0 || word == 0.0 || word == 1.0).then_some(word)
}

pub(crate) fn word_finite(word: f64) -> Option<f64> {
    word.is_finite().then_some(word)
}

#[cfg(test)]
pub(crate) mod test_support {
    use super::{Friction, StictionModel};

    /// Feeds `ops` one sample each and returns the MVs.
    pub fn run<M: StictionModel>(fs: f64, fd: f64, ops: &[f64]) -> Vec<f64> {
        let friction = Friction::new(fs, fd).expect("test valve is valid");
        let mut model = M::at_rest(ops[0]);
        ops[1..]
            .iter()
            .map(|&op| model.sample(&friction, op).mv)
            .collect()
    }

    /// A ramp from `from` to `to` in `n` equal samples (excluding `from`).
    pub fn ramp(from: f64, to: f64, n: usize) -> Vec<f64> {
        (1..=n)
            .map(|i| from + (to - from) * i as f64 / n as f64)
            .collect()
    }

    pub fn assert_close(actual: &[f64], expected: &[f64]) {
        assert_eq!(actual.len(), expected.len(), "lengths differ");
        for (k, (a, e)) in actual.iter().zip(expected).enumerate() {
            assert!((a - e).abs() < 1e-9, "sample {k}: MV {a} != expected {e}");
        }
    }

    /// Saves and restores a model and checks that nothing was lost.
    pub fn round_trip<M: StictionModel>(model: &M) {
        let mut words = Vec::new();
        model.save(&mut words);
        assert_eq!(words.len(), M::WORDS);
        assert_eq!(M::restore(&words).as_ref(), Some(model));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn friction_rejects_invalid_bands() {
        assert!(matches!(
            Friction::new(-1.0, 0.0),
            Err(FrictionError::NegativeStatic { .. })
        ));
        assert!(matches!(
            Friction::new(1.0, 1.5),
            Err(FrictionError::DynamicExceedsStatic { .. })
        ));
        assert!(matches!(
            Friction::new(1.0, -1.5),
            Err(FrictionError::DynamicExceedsStatic { .. })
        ));
        assert!(matches!(
            Friction::new(f64::NAN, 0.0),
            Err(FrictionError::NotFinite { .. })
        ));
        assert!(Friction::new(2.0, -2.0).is_ok(), "overshoot case J > S");
        let f = Friction::new(32.22, 26.72).unwrap();
        assert!((f.stickband() - 58.94).abs() < 1e-12);
        assert!((f.slip_jump() - 5.5).abs() < 1e-12);
    }

    #[test]
    fn model_codes_round_trip() {
        for &kind in ModelKind::ALL {
            assert_eq!(ModelKind::from_code(kind.code()), Some(kind));
        }
        // The codes are 1..N without gaps: the parameter's range says exactly which exist.
        let (low, high) = ModelKind::code_range();
        assert_eq!((low, high as usize), (1, ModelKind::ALL.len()));
        assert!(ModelKind::listing().starts_with("1 revised, 2 twoLayer"));
        assert_eq!(ModelKind::from_code(0), None);
        assert_eq!(ModelKind::from_code(6), None);
    }

    #[test]
    fn restore_rejects_wrong_word_count() {
        let valve = Valve::at_rest(ModelKind::Revised, 10.0);
        let mut words = Vec::new();
        valve.save(&mut words);
        assert_eq!(Valve::restore(ModelKind::Revised, &words), Some(valve));
        words.push(0.0);
        assert_eq!(Valve::restore(ModelKind::Revised, &words), None);
    }

    #[test]
    fn saved_words_are_checked_one_by_one() {
        // A saved state's direction is -1, 0 or 1 and a flag 0 or 1; anything else is refused.
        for d in [-1.0, 0.0, 1.0] {
            assert_eq!(word_direction(d), Some(d));
        }
        for d in [-2.0, -0.5, 0.5, 2.0, f64::NAN] {
            assert_eq!(word_direction(d), None, "{d}");
        }
        assert_eq!((word_flag(0.0), word_flag(1.0)), (Some(false), Some(true)));
        assert_eq!((word_flag(0.5), word_flag(-1.0)), (None, None));
        assert_eq!(word_finite(f64::INFINITY), None);
    }
}
