//! Injected faults (all off by default) and the one time-window type that says when each acts.
use crate::Real;
use serde::{Deserialize, Serialize};

/// When a fault acts: from `start_s` (inclusive) until `end_s` (exclusive; infinite for a
/// fault that lasts), and only if enabled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    pub enabled: bool,
    pub start_s: Real,
    pub end_s: Real,
}

impl Window {
    pub fn new(enabled: bool, start_s: Real, duration_s: Real) -> Window {
        Window {
            enabled,
            start_s,
            end_s: start_s + duration_s,
        }
    }

    /// A window that, once open, stays open.
    pub fn from(enabled: bool, start_s: Real) -> Window {
        Window::new(enabled, start_s, Real::INFINITY)
    }

    pub fn active(&self, t: Real) -> bool {
        self.enabled && t >= self.start_s && t < self.end_s
    }
}

/// Whether a fault's tip list (indices into the acting cylinders, empty = all) names `a`.
fn names_tip(tips: &[usize], a: usize) -> bool {
    tips.is_empty() || tips.contains(&a)
}

impl FtDropout {
    pub fn window(&self) -> Window {
        Window::new(self.enabled, self.start_s, self.duration_s)
    }
}

impl FtBiasStep {
    pub fn window(&self) -> Window {
        Window::from(self.enabled, self.t_s)
    }
}

impl TipRetreat {
    pub fn window(&self) -> Window {
        Window::from(self.enabled, self.t_s)
    }
    /// Whether acting tip `a` retreats at `t`.
    pub fn acts_on(&self, a: usize, t: Real) -> bool {
        self.window().active(t) && names_tip(&self.tips, a)
    }
}

impl TipStuck {
    pub fn window(&self) -> Window {
        Window::from(self.enabled, self.t_s)
    }
    /// Whether acting tip `a`'s valve is stuck open at `t`.
    pub fn acts_on(&self, a: usize, t: Real) -> bool {
        self.window().active(t) && names_tip(&self.tips, a)
    }
}

impl EncoderGlitch {
    pub fn window(&self) -> Window {
        Window::new(self.enabled, self.start_s, self.duration_s)
    }
}

/// Faults injected into a run (issue 7), each off unless `enabled`. Times are sim times (s);
/// tips are indices into the acting cylinders (0 = the first acting one; an empty list
/// means all of them).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Faults {
    pub ft_dropout: FtDropout,
    pub ft_bias_step: FtBiasStep,
    pub tip_retreat: TipRetreat,
    pub tip_stuck: TipStuck,
    pub encoder_glitch: EncoderGlitch,
}

/// How a dropped-out F/T sensor reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum DropoutKind {
    /// Lost samples (NaN, flagged invalid by the interface).
    #[default]
    Nan,
    /// The last reading repeats unchanged (a hung interface: looks valid).
    Frozen,
}

/// The F/T sensor stops reading from `start_s` for `duration_s`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FtDropout {
    pub enabled: bool,
    pub start_s: Real,
    pub duration_s: Real,
    pub kind: DropoutKind,
}
impl Default for FtDropout {
    fn default() -> Self {
        FtDropout {
            enabled: false,
            start_s: 9.0,
            duration_s: 0.02,
            kind: DropoutKind::Nan,
        }
    }
}

/// The F/T bias jumps at `t_s` by the given amounts (in S), e.g. a temperature step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FtBiasStep {
    pub enabled: bool,
    pub t_s: Real,
    pub force_n: [Real; 3],
    pub torque_nm: [Real; 3],
}
impl Default for FtBiasStep {
    fn default() -> Self {
        FtBiasStep {
            enabled: false,
            t_s: 9.0,
            force_n: [0.0; 3],
            torque_nm: [0.0; 3],
        }
    }
}

/// From `t_s` the tips retract at `speed_m_s` (contact is lost; slower than the force law
/// can follow, about 0.13 m/s here, the segment chases them and contact is regained).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TipRetreat {
    pub enabled: bool,
    pub t_s: Real,
    pub speed_m_s: Real,
    pub tips: Vec<usize>,
}
impl Default for TipRetreat {
    fn default() -> Self {
        TipRetreat {
            enabled: false,
            t_s: 6.0,
            speed_m_s: 0.5,
            tips: Vec::new(),
        }
    }
}

/// From `t_s` the tips' valves stick open: each pushes at its force limit whatever the
/// schedule, following the segment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TipStuck {
    pub enabled: bool,
    pub t_s: Real,
    pub tips: Vec<usize>,
}
impl Default for TipStuck {
    fn default() -> Self {
        TipStuck {
            enabled: false,
            t_s: 6.0,
            tips: vec![0],
        }
    }
}

/// Encoder `joint` (1..6) reads `offset` (rad or m) off for `duration_s` from `start_s`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EncoderGlitch {
    pub enabled: bool,
    pub joint: usize,
    pub start_s: Real,
    pub duration_s: Real,
    pub offset: Real,
}
impl Default for EncoderGlitch {
    fn default() -> Self {
        EncoderGlitch {
            enabled: false,
            joint: 2,
            start_s: 9.5,
            duration_s: 0.005,
            offset: 0.01,
        }
    }
}

/// Bits of the trace's `faults` column (which injected faults are active at a sample).
pub mod fault_bits {
    pub const FT_DROPOUT: u32 = 1;
    pub const FT_SATURATED: u32 = 2;
    pub const FT_BIAS_STEP: u32 = 4;
    pub const TIP_RETREAT: u32 = 8;
    pub const TIP_STUCK: u32 = 16;
    pub const ENCODER_GLITCH: u32 = 32;
}
