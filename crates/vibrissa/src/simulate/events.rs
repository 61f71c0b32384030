//! Events (the paper's contacts and releases): switching the constraint set at an onset or a
//! release with the M-orthogonal projection of the state (Gauss's principle), the breaks of the
//! motion programs, and the location of an event between two checks by regula falsi.

use super::Event;
use super::EventKind;
use super::runner::Runner;
use crate::error::Result;

impl Runner<'_> {
    /// Switches to the constraint set `mask` at self.t, projecting the state (Gauss's principle).
    pub(super) fn switch(&mut self, mask: u64) -> Result<()> {
        let (u, v) = self.coordinates(self.t, &self.z);
        self.set = self.set_for(mask)?;
        let g = self.prescribed(self.t);
        let n = u.len();
        let mut w = u;
        let mut wd = v;
        for (c, phi) in self.set.sys.lift.iter().enumerate() {
            for j in 0..n {
                w[j] -= g[c][0] * phi[j];
                wd[j] -= g[c][1] * phi[j];
            }
        }
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let q: Vec<f64> = self
            .set
            .sys
            .mass_vectors
            .iter()
            .map(|mv| dot(mv, &w))
            .collect();
        let qd: Vec<f64> = self
            .set
            .sys
            .mass_vectors
            .iter()
            .map(|mv| dot(mv, &wd))
            .collect();
        self.set_state(&q, &qd);
        Ok(())
    }

    /// The next time after self.t at which a program changes piece (or a snapshot is due).
    pub(super) fn next_break(&self, snapshots: &[f64], next_snapshot: usize) -> f64 {
        let mut t = self.base_pieces[self.base_piece].t1;
        for (o, pieces) in self.object_pieces.iter().enumerate() {
            t = t.min(pieces[self.object_piece[o]].t1);
        }
        if let Some(&s) = snapshots.get(next_snapshot) {
            t = t.min(s);
        }
        t
    }

    /// Moves every program whose piece ends at or before self.t to its next piece, applying the
    /// velocity jumps of the prescribed coordinates as jumps of the modal velocities.
    pub(super) fn apply_breaks(&mut self) {
        let t = self.t;
        let before = self.prescribed(t);
        let (q, mut qd) = self.modal_state(t, &self.z);
        let mut changed = false;
        while self.base_pieces[self.base_piece].t1 <= t {
            self.base_piece += 1;
            changed = true;
        }
        for o in 0..self.object_pieces.len() {
            while self.object_pieces[o][self.object_piece[o]].t1 <= t {
                self.object_piece[o] += 1;
                changed = true;
            }
        }
        if !changed {
            return;
        }
        let after = self.prescribed(t);
        for (i, v) in qd.iter_mut().enumerate() {
            for c in 0..after.len() {
                *v -= self.set.sys.coupling[i][c] * (after[c][1] - before[c][1]);
            }
        }
        self.set_state(&q, &qd);
    }

    /// Finds the first root in (self.t, t1] of the event functions that are negative at t1.
    pub(super) fn locate(&self, t1: f64, candidates: &[(usize, bool)]) -> (f64, usize, bool) {
        let value = |t: f64, o: usize, is_release: bool| -> f64 {
            let obs = self.observe(t, &self.advanced(t));
            if is_release {
                let c = self.set.slot[o].expect("active object");
                self.exp.objects[o].side.sign() * obs.q_force[c]
            } else {
                obs.gap[o]
            }
        };
        // If no candidate is negative at t1 on re-evaluation (the sample-to-sample recurrence and the
        // direct exponential differ by rounding), the first one fires at t1.
        let mut best = (t1, candidates[0].0, candidates[0].1);
        for &(o, rel) in candidates {
            let (a, b) = (self.t, t1.min(best.0));
            let fa = value(a, o, rel);
            let fb = value(b, o, rel);
            if fb >= 0.0 {
                continue;
            }
            if fa < 0.0 {
                // Negative already: the event is now.
                best = (self.t, o, rel);
                break;
            }
            let (_, b) = crate::numeric::roots::illinois(|t| value(t, o, rel), a, b, fa, fb, 1e-13);
            if b <= best.0 {
                best = (b, o, rel);
            }
        }
        best
    }

    /// Switches to `mask` at self.t and records the events (one per object whose state changed).
    pub(super) fn event_switch(
        &mut self,
        mask: u64,
        events: &mut Vec<Event>,
        ei_l3: f64,
    ) -> Result<()> {
        let old = self.set.mask;
        let t = self.t;
        let obs = self.observe(t, &self.z);
        let (e0, _) = self.energy_power(t, &self.z, &obs);
        self.switch(mask)?;
        let obs = self.observe(t, &self.z);
        let (e1, _) = self.energy_power(t, &self.z, &obs);
        let angle = self.base_pieces[self.base_piece].eval(t)[0] / self.whisker.length();
        for o in 0..self.nodes.len() {
            let (was, is) = (old >> o & 1 == 1, mask >> o & 1 == 1);
            if was == is {
                continue;
            }
            events.push(Event {
                kind: if is {
                    EventKind::Contact
                } else {
                    EventKind::Detach
                },
                object: o,
                time: t,
                angle,
                distance: self.exp.objects[o].distance,
                contact: self.contact[o],
                position: self.object_position(o, t),
                energy_change: ei_l3 * (e1 - e0),
            });
        }
        Ok(())
    }
}
