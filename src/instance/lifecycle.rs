//! The instance's life: the experiment, Initialization Mode, terminate and reset.

use super::{InitialisedValve, Instance, StopTime};
use crate::instance::modes::{Interface, Mode};
use crate::instance::refusal::{CallResult, Refusal};
use crate::model::{Friction, ModelKind, Valve};

impl Instance {
    pub fn setup_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> CallResult<()> {
        self.set_experiment(start_time, stop_time)
    }

    fn set_experiment(&mut self, start_time: f64, stop_time: Option<f64>) -> CallResult<()> {
        if !start_time.is_finite() {
            return Err(Refusal::StartTime { start: start_time });
        }
        if let Some(stop) = stop_time
            && !(stop.is_finite() && stop >= start_time)
        {
            return Err(Refusal::StopTime {
                stop,
                start: start_time,
            });
        }
        self.state.time = start_time;
        self.state.sampled_until = start_time;
        self.state.stop_time = StopTime::new(stop_time);
        Ok(())
    }

    /// The experiment and Initialization Mode in one call, as FMI 3.0 has it.
    pub fn enter_initialization_mode_at(
        &mut self,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> CallResult<()> {
        self.set_experiment(start_time, stop_time)?;
        self.state.mode = Mode::InitializationMode;
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) -> CallResult<()> {
        self.state.mode = Mode::InitializationMode;
        Ok(())
    }

    /// Checks every parameter and puts the valve at rest at the initial OP.
    pub fn exit_initialization_mode(&mut self) -> CallResult<()> {
        let friction = Friction::new(self.state.fs, self.state.fd).map_err(Refusal::Friction)?;
        let Some(kind) = ModelKind::from_code(self.state.model) else {
            return Err(Refusal::UnknownModel {
                code: self.state.model,
            });
        };
        if !self.state.op.is_finite() {
            return Err(Refusal::RestingOpNotFinite { op: self.state.op });
        }
        if self.state.interface == Interface::ModelExchange && self.state.ts <= 0.0 {
            return Err(Refusal::ModelExchangeWithoutTs { ts: self.state.ts });
        }
        self.state.running = Some(InitialisedValve::new(
            friction,
            Valve::at_rest(kind, self.state.op),
        ));
        self.state.sampled_until = self.state.time;
        self.state.mode = match self.state.interface {
            Interface::CoSimulation => Mode::StepComplete,
            Interface::ModelExchange => Mode::EventMode,
        };
        Ok(())
    }

    pub fn terminate(&mut self) {
        self.state.mode = Mode::Terminated;
    }

    /// Back to the state right after instantiation, with the default parameters.
    pub fn reset(&mut self) {
        *self = Self::for_interface(self.state.interface);
    }
}
