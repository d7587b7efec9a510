//! Supervision of the controller's inputs (not in the paper): the F/T reading (lost, frozen
//! or saturated readings are held, a timeout falls back to position control) and the
//! contact (a C.y force inside eq. (16)'s dead band for a while releases it).
use crate::scenario;
use crate::sensor::FtReading;
use crate::Real;
use nalgebra::Vector3;

type V3 = Vector3<Real>;

/// Whether `n` samples of period `dt` last at least `span_s` (with a tolerance for the
/// round-off of `n · dt`).
fn lasted(n: u64, dt: Real, span_s: Real) -> bool {
    n as Real * dt >= span_s - 1e-12
}

/// The F/T reading's supervision: a lost (NaN or flagged invalid), frozen (its sample
/// counter did not advance: a hung interface) or saturated reading is replaced by the last
/// good one. A steady reading with an advancing counter is fresh, however constant.
#[derive(Debug, Clone, Default)]
pub struct FtSupervisor {
    prev_seq: Option<u64>,
    /// Suspect readings in a row.
    bad_run: u64,
    /// The last good reading (force, torque in S).
    pub force_S: V3,
    pub torque_S: V3,
}

impl FtSupervisor {
    /// Checks a reading; returns whether it is held (replaced by the last good one).
    pub fn check(&mut self, r: &FtReading) -> bool {
        let (f, t) = (r.force_S, r.torque_S);
        let finite = f.iter().chain(t.iter()).all(|v| v.is_finite());
        let frozen = self.prev_seq == Some(r.seq);
        self.prev_seq = Some(r.seq);
        let held = !r.valid || !finite || frozen || r.saturated;
        if held {
            self.bad_run += 1;
        } else {
            self.bad_run = 0;
            self.force_S = f;
            self.torque_S = t;
        }
        held
    }

    /// Whether the suspect readings have lasted `timeout_s`.
    pub fn timed_out(&self, dt: Real, timeout_s: Real) -> bool {
        lasted(self.bad_run, dt, timeout_s)
    }
}

/// A release in progress: S fades out along a half cosine from update `since`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Release {
    pub since: u64,
    /// The F/T fallback (latched for the rest of the run), else a lost contact.
    pub fallback: bool,
}

/// The contact's supervision.
#[derive(Debug, Clone, Default)]
pub struct ContactSupervisor {
    /// Samples in a row with the C.y force in the dead band while engaged.
    below_run: u64,
    /// Samples in a row of contact while engaged.
    contact_run: u64,
    /// Whether the current loss follows a settled contact (10 × `contact_loss_s`).
    hold_spell: bool,
    pub release: Option<Release>,
}

impl ContactSupervisor {
    /// Observes the raw C.y force `f_cy` (engaged: the force axis is engaged; held: the
    /// reading is not fresh); returns whether the contact counts as lost at this sample.
    pub fn observe(
        &mut self,
        engaged: bool,
        held: bool,
        f_cy: Real,
        c: &scenario::Controller,
        dt: Real,
    ) -> bool {
        let sel = &c.selection;
        let lost = engaged && !held && f_cy < sel.f_ref1_n && f_cy > sel.f_ref2_n;
        if lost {
            if self.below_run == 0 {
                // a loss after a settled contact holds the laws' outputs from before it;
                // the bounces of a first contact do not
                self.hold_spell = lasted(self.contact_run, dt, 10.0 * c.contact_loss_s);
            }
            self.below_run += 1;
            self.contact_run = 0;
        } else {
            self.below_run = 0;
            self.contact_run = if engaged { self.contact_run + 1 } else { 0 };
        }
        lost
    }

    /// The release to begin at this sample, if any: the F/T fallback when the reading has
    /// timed out (unless already latched), else a contact release when the loss has lasted
    /// `contact_loss_s` and no release runs.
    pub fn begins(&self, ft_timed_out: bool, dt: Real, contact_loss_s: Real) -> Option<bool> {
        let latched = self.release.is_some_and(|r| r.fallback);
        if !latched && ft_timed_out {
            Some(true)
        } else if self.release.is_none() && lasted(self.below_run, dt, contact_loss_s) {
            Some(false)
        } else {
            None
        }
    }

    /// The release's gain on S at update `now`: 1 without one, then `½(1 + cos πr)` over
    /// its ramp. Returns `(gain, ended)`: a contact release ends when its ramp is done.
    pub fn gain(&mut self, now: u64, dt: Real, c: &scenario::Controller) -> (Real, bool) {
        let Some(r) = self.release else {
            return (1.0, false);
        };
        let ramp = if r.fallback {
            c.ft_fallback_ramp_s
        } else {
            c.release_ramp_s
        };
        let x = (now - r.since) as Real * dt / ramp.max(1e-12);
        let ended = x >= 1.0 && !r.fallback;
        if ended {
            self.release = None;
        }
        (
            0.5 * (1.0 + (std::f64::consts::PI * x.min(1.0)).cos()),
            ended,
        )
    }

    /// Whether the force and impedance laws' outputs are frozen: during a release, and from
    /// the first lost sample of a loss after a settled contact.
    pub fn holds_laws(&self, lost: bool) -> bool {
        self.release.is_some() || (lost && self.hold_spell)
    }

    pub fn fallback(&self) -> bool {
        self.release.is_some_and(|r| r.fallback)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reading(f: [Real; 3], seq: u64) -> FtReading {
        FtReading {
            force_S: V3::from(f),
            torque_S: V3::zeros(),
            valid: true,
            saturated: false,
            seq,
        }
    }

    /// A reading whose counter did not advance is frozen, whatever its value; a steady
    /// value with an advancing counter (a constant bias, zero noise) is fresh; a NaN is
    /// held; the timeout counts suspect readings in a row.
    #[test]
    fn ft_supervisor_holds_frozen_and_lost_readings() {
        let mut s = FtSupervisor::default();
        assert!(!s.check(&reading([0.0; 3], 1)));
        assert!(!s.check(&reading([117.7, 0.0, 0.0], 2)));
        assert!(
            !s.check(&reading([117.7, 0.0, 0.0], 3)),
            "a steady bias is fresh"
        );
        assert!(s.check(&reading([117.7, 0.0, 0.0], 3)), "a frozen reading");
        assert!(s.check(&reading([Real::NAN, 0.0, 0.0], 4)));
        assert_eq!(
            s.force_S,
            V3::new(117.7, 0.0, 0.0),
            "the last good one is kept"
        );
        assert!(s.timed_out(0.001, 0.002) && !s.timed_out(0.001, 0.003));
        assert!(!s.check(&reading([1.0, 2.0, 3.5], 5)));
        assert!(!s.timed_out(0.001, 0.001));
    }

    /// A contact release starts after `contact_loss_s` in the dead band, fades S along a
    /// half cosine and ends after its ramp; an F/T timeout latches the fallback.
    #[test]
    fn contact_release_fades_and_ends() {
        let c = scenario::Controller {
            contact_loss_s: 0.003,
            release_ramp_s: 0.004,
            ..Default::default()
        };
        let dt = 0.001;
        let mut s = ContactSupervisor::default();
        for _ in 0..2 {
            assert!(s.observe(true, false, 0.0, &c, dt));
            assert_eq!(s.begins(false, dt, c.contact_loss_s), None);
        }
        assert!(s.observe(true, false, 0.0, &c, dt));
        assert_eq!(s.begins(false, dt, c.contact_loss_s), Some(false));
        s.release = Some(Release {
            since: 10,
            fallback: false,
        });
        assert_eq!(s.gain(10, dt, &c), (1.0, false));
        let (g, _) = s.gain(12, dt, &c);
        assert!((g - 0.5).abs() < 1e-15, "half-way: {g}");
        assert!(s.holds_laws(false));
        assert_eq!(s.gain(14, dt, &c), (0.0, true));
        assert_eq!(s.release, None);
        assert_eq!(s.begins(true, dt, c.contact_loss_s), Some(true));
        s.release = Some(Release {
            since: 0,
            fallback: true,
        });
        assert_eq!(s.begins(true, dt, c.contact_loss_s), None, "latched");
        assert_eq!(s.gain(100, dt, &c).1, false, "a fallback never ends");
        // a force outside the dead band is contact, not loss
        let mut s = ContactSupervisor::default();
        assert!(!s.observe(true, false, 25.0, &c, dt));
        assert!(
            !s.observe(true, true, 0.0, &c, dt),
            "a held reading is not a loss"
        );
    }
}
