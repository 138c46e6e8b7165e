//! [`FaultyGripper`]: a plan applied to any [`Gripper`].

use std::ops::ControlFlow;

use tactile_core::{Action, Error, Frame, Gripper, JointSpec, PadSpec, Recording, Result};

use super::{FaultInjector, FaultPlan, FrameOutcome, check_frame};

/// A [`Gripper`] with a [`FaultPlan`]: every frame of every action goes through the plan.
///
/// The inner device streams ([`Gripper::execute_streaming`]) and the wrapper stops it
/// where a link fault fires, so an interrupted action really stops part-way. Time for
/// drift and staleness runs on across actions (each action adds its last frame's time).
///
/// - dropped or duplicated frames: the recording has fewer or repeated frames;
/// - a garbled or truncated frame fails the host's frame check ([`check_frame`]): the
///   action is an [`Error::Interrupted`] whose reason names the check, keeping every frame
///   delivered before it;
/// - a disconnect: [`Error::Interrupted`] keeping the frames delivered; the next action
///   reconnects and completes.
///
/// ```
/// use tactile_core::{Action, Gripper};
/// use tactile_hw::fault::{Fault, FaultPlan, FaultyGripper};
/// use tactile_hw::strain_gripper::{StrainGaugeGripperSim, StrainGripperConfig, paper1_catalog};
/// let mut sim = StrainGaugeGripperSim::new(StrainGripperConfig::default(), 7)?;
/// sim.place(&paper1_catalog(1)[0]);
/// let plan = FaultPlan::single(Fault::Disconnect { after_frames: 4 }, 1);
/// let mut g = FaultyGripper::new(sim, plan)?;
/// let palpate = Action { primitive: "palpate".into(), configuration: vec![0.0], speed: 200.0 };
/// let e = g.execute(&palpate).unwrap_err();
/// assert_eq!(e.partial_recording().unwrap().frames.len(), 4);
/// assert_eq!(g.execute(&palpate)?.frames.len(), 10); // reconnected
/// # Ok::<(), tactile_core::Error>(())
/// ```
#[derive(Debug)]
pub struct FaultyGripper<G> {
    inner: G,
    injector: FaultInjector,
    name: String,
}

impl<G: Gripper> FaultyGripper<G> {
    /// Wrap `inner` with `plan`.
    ///
    /// # Errors
    /// As [`FaultPlan::check`] against the gripper's pads.
    pub fn new(inner: G, plan: FaultPlan) -> Result<Self> {
        let injector = FaultInjector::new(plan, inner.pads())?;
        let name = inner.name().to_string();
        Ok(Self {
            inner,
            injector,
            name,
        })
    }

    /// The wrapped gripper (to place or present objects).
    pub fn inner(&self) -> &G {
        &self.inner
    }

    /// The wrapped gripper, mutably.
    pub fn inner_mut(&mut self) -> &mut G {
        &mut self.inner
    }

    /// The injector (plan, frames delivered).
    pub fn injector(&self) -> &FaultInjector {
        &self.injector
    }
}

impl<G: Gripper> Gripper for FaultyGripper<G> {
    fn name(&self) -> &str {
        &self.name
    }

    fn joints(&self) -> &[JointSpec] {
        self.inner.joints()
    }

    fn pads(&self) -> &[PadSpec] {
        self.inner.pads()
    }

    fn primitives(&self) -> Vec<String> {
        self.inner.primitives()
    }

    fn execute(&mut self, action: &Action) -> Result<Recording> {
        self.execute_streaming(action, &mut |_| ControlFlow::Continue(()))
    }

    fn execute_streaming(
        &mut self,
        action: &Action,
        on_frame: &mut dyn FnMut(&Frame) -> ControlFlow<()>,
    ) -> Result<Recording> {
        let pads = self.inner.pads().to_vec();
        let injector = &mut self.injector;
        let mut out: Vec<Frame> = Vec::new();
        let mut failure: Option<String> = None;
        let mut last_t = 0.0f64;
        let rec = self.inner.execute_streaming(action, &mut |f| {
            last_t = last_t.max(f.time_s);
            match injector.frame(f.clone()) {
                FrameOutcome::Deliver(frames) => {
                    for g in frames {
                        let flow = on_frame(&g);
                        out.push(g);
                        if flow.is_break() {
                            return ControlFlow::Break(());
                        }
                    }
                    ControlFlow::Continue(())
                }
                FrameOutcome::Garbled(g) | FrameOutcome::Truncated(g) => {
                    let why = check_frame(&pads, &g)
                        .err()
                        .map_or_else(|| "a corrupted frame".to_string(), |e| e.to_string());
                    failure = Some(format!("bad frame after {} good one(s): {why}", out.len()));
                    ControlFlow::Break(())
                }
                FrameOutcome::Disconnected => {
                    failure = Some(format!(
                        "link dropped after {} frame(s) of this action; the next action reconnects",
                        out.len()
                    ));
                    ControlFlow::Break(())
                }
            }
        });
        self.injector.advance(last_t);
        let mut rec = rec?;
        rec.frames = out;
        match failure {
            Some(reason) => Err(Error::Interrupted {
                reason,
                partial: Box::new(rec),
            }),
            None => Ok(rec),
        }
    }
}

/// A faulty hand is still a hand: paper 2's grasp protocol
/// ([`crate::household::simulate_grasps`]) runs on it unchanged.
impl<G: crate::household::HandSim> crate::household::HandSim for FaultyGripper<G> {
    fn present(&mut self, object: &crate::household::HouseholdObject) -> Result<()> {
        self.inner.present(object)
    }

    fn start_series(&mut self, series_seed: u64) {
        self.inner.start_series(series_seed);
    }

    fn grasp_action(&self) -> Action {
        self.inner.grasp_action()
    }
}
