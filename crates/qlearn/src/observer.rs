//! Watching a control loop step by step: one trait for every loop of the project, whatever it
//! shows of a step (a simulated step with its pose, a real-time cycle with its position
//! counters).

use crate::learner::Learner;

/// Something that watches every step of a control loop: a recording, a figure's curves, a
/// progress bar.
///
/// `V` is what the loop shows of one step; `L` the learner it drives, passed after the step's
/// learning update (so that what it reports, [`Learner::assess`] say, already includes the
/// step), or `None` when a fixed controller acts. An observer that must know where the run
/// starts is told so when it is made. The crate that defines a view also implements the
/// observer that watches nothing, `()`, for it.
pub trait Observer<V: ?Sized, L: ?Sized = dyn Learner> {
    /// What watching can fail with; a loop stops at the first error and reports it.
    type Error;

    /// Called after every step.
    fn step(&mut self, view: &V, learner: Option<&L>) -> Result<(), Self::Error>;

    /// Called once after the last step of a run that did not fail (an observer that owns a
    /// file completes it here).
    fn end(&mut self) -> Result<(), Self::Error> {
        Ok(())
    }
}

/// An observer lent to a run (so that its owner can read it afterwards).
impl<V: ?Sized, L: ?Sized, O: Observer<V, L> + ?Sized> Observer<V, L> for &mut O {
    type Error = O::Error;

    fn step(&mut self, view: &V, learner: Option<&L>) -> Result<(), O::Error> {
        (**self).step(view, learner)
    }

    fn end(&mut self) -> Result<(), O::Error> {
        (**self).end()
    }
}

/// Two observers watching the same run (a recording and a figure's curves, say), the first's
/// error type reporting both.
impl<V: ?Sized, L: ?Sized, A: Observer<V, L>, B: Observer<V, L>> Observer<V, L> for (A, B)
where
    A::Error: From<B::Error>,
{
    type Error = A::Error;

    fn step(&mut self, view: &V, learner: Option<&L>) -> Result<(), A::Error> {
        self.0.step(view, learner)?;
        Ok(self.1.step(view, learner)?)
    }

    fn end(&mut self) -> Result<(), A::Error> {
        self.0.end()?;
        Ok(self.1.end()?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Counts the steps it sees; fails at step `fail_at`.
    struct Count {
        seen: u32,
        fail_at: u32,
        ended: bool,
    }

    impl Observer<u32, ()> for Count {
        type Error = u32;

        fn step(&mut self, view: &u32, _: Option<&()>) -> Result<(), u32> {
            self.seen += 1;
            if *view == self.fail_at {
                return Err(*view);
            }
            Ok(())
        }

        fn end(&mut self) -> Result<(), u32> {
            self.ended = true;
            Ok(())
        }
    }

    fn count(fail_at: u32) -> Count {
        Count {
            seen: 0,
            fail_at,
            ended: false,
        }
    }

    #[test]
    fn a_pair_shows_both_every_step_and_stops_at_the_first_error() {
        let (mut a, mut b) = (count(0), count(3));
        let mut pair = (&mut a, &mut b);
        for step in 1..=2 {
            pair.step(&step, None).unwrap();
        }
        assert_eq!(pair.step(&3, None), Err(3));
        pair.end().unwrap();
        assert_eq!((a.seen, b.seen), (3, 3));
        assert!(a.ended && b.ended);
        let (mut a, mut b) = (count(2), count(0));
        assert_eq!((&mut a, &mut b).step(&2, None), Err(2));
        // The second never saw the step the first failed on.
        assert_eq!(b.seen, 0);
    }
}
