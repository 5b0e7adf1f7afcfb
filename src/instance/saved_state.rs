//! The serialized FMU state: a versioned, self-checking byte layout (little-endian).
//!
//! ```text
//! magic "SVSTATE\0" | version u16 | interface digest u128 | body length u32 | body | check u64
//! body: machine state u8 | model i32 | fs, fd, op, dOP/dt, Ts, time f64 | has stop u8 | stop f64
//!       | interface u8 | sampled until f64 | running u8 [ | model kind u8 | word count u8
//!       | words f64... ]
//! ```
//! The interface digest rejects states of another FMU or another interface version; the check
//! (FNV-1a over all bytes before it) rejects corrupt ones. Every field is validated on reading.

use super::{InitialisedValve, State, StopTime};
use crate::instance::modes::{Interface, Mode};
use crate::interface::variables::{self, fnv1a_128};
use crate::model::{Friction, ModelKind, Valve};

const MAGIC: &[u8; 8] = b"SVSTATE\0";
/// 2: Ts and the pending input derivative. 3: the interface (Co-Simulation or Model Exchange),
/// the Model Exchange machine states and the time sampled up to.
pub const FORMAT_VERSION: u16 = 3;

fn interface_digest() -> u128 {
    static DIGEST: std::sync::OnceLock<u128> = std::sync::OnceLock::new();
    *DIGEST.get_or_init(|| fnv1a_128(variables::guid().as_bytes()))
}

fn check(bytes: &[u8]) -> u64 {
    fnv1a_128(bytes) as u64
}

pub fn to_bytes(state: &State) -> Vec<u8> {
    let mut body = Vec::with_capacity(96);
    body.push(state.mode.code());
    body.extend(state.model.to_le_bytes());
    for x in [
        state.fs,
        state.fd,
        state.op,
        state.op_slope,
        state.ts,
        state.time,
    ] {
        body.extend(x.to_le_bytes());
    }
    let stop_time = state.stop_time.get();
    body.push(u8::from(stop_time.is_some()));
    body.extend(stop_time.unwrap_or(0.0).to_le_bytes());
    body.push(state.interface.code());
    body.extend(state.sampled_until.to_le_bytes());
    match &state.running {
        None => body.push(0),
        Some(running) => {
            body.push(1);
            body.push(running.valve().kind().code() as u8);
            let mut words = Vec::new();
            running.valve().save(&mut words);
            body.push(words.len() as u8);
            for w in words {
                body.extend(w.to_le_bytes());
            }
        }
    }
    frame(&body)
}

/// Puts a body between the header (magic, version, interface digest, length) and the check.
/// Public for the fuzzer, which feeds framed arbitrary bodies to [`from_bytes`].
pub fn frame(body: &[u8]) -> Vec<u8> {
    let mut bytes = Vec::with_capacity(body.len() + 38);
    bytes.extend(MAGIC);
    bytes.extend(FORMAT_VERSION.to_le_bytes());
    bytes.extend(interface_digest().to_le_bytes());
    bytes.extend((body.len() as u32).to_le_bytes());
    bytes.extend(body);
    let sum = check(&bytes);
    bytes.extend(sum.to_le_bytes());
    bytes
}

/// Reads fields off the front of a byte slice.
struct Reader<'a> {
    bytes: &'a [u8],
}

impl<'a> Reader<'a> {
    fn take<const N: usize>(&mut self) -> Result<[u8; N], String> {
        let (head, rest) = self
            .bytes
            .split_first_chunk::<N>()
            .ok_or("the byte string is truncated")?;
        self.bytes = rest;
        Ok(*head)
    }

    fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take::<1>()?[0])
    }

    fn flag(&mut self, what: &str) -> Result<bool, String> {
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            other => Err(format!("{what} flag is {other}, not 0 or 1")),
        }
    }

    fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_le_bytes(self.take()?))
    }
}

/// Parses and validates a serialized state; the error says what is wrong with it.
pub fn from_bytes(bytes: &[u8]) -> Result<State, String> {
    let Some((signed, sum)) = bytes.split_last_chunk::<8>() else {
        return Err("the byte string is too short to be a StictionValve state".into());
    };
    let mut reader = Reader { bytes: signed };
    if &reader.take::<8>()? != MAGIC {
        return Err("it is not a StictionValve FMU state (wrong magic bytes)".into());
    }
    let version = u16::from_le_bytes(reader.take()?);
    if version != FORMAT_VERSION {
        return Err(format!(
            "state format version {version} is not supported (this FMU reads {FORMAT_VERSION})"
        ));
    }
    if u128::from_le_bytes(reader.take()?) != interface_digest() {
        return Err("the state was saved by an FMU with another interface (GUID)".into());
    }
    let body_len = u32::from_le_bytes(reader.take()?) as usize;
    if body_len != reader.bytes.len() {
        return Err(format!(
            "the body length {body_len} does not match the {} bytes present",
            reader.bytes.len()
        ));
    }
    if check(signed) != u64::from_le_bytes(*sum) {
        return Err("the check sum does not match: the bytes are corrupt".into());
    }
    let mode_code = reader.u8()?;
    let mode = Mode::from_code(mode_code)
        .ok_or_else(|| format!("machine state code {mode_code} is unknown"))?;
    let model = i32::from_le_bytes(reader.take()?);
    let (fs, fd, op) = (reader.f64()?, reader.f64()?, reader.f64()?);
    let (op_slope, ts, time) = (reader.f64()?, reader.f64()?, reader.f64()?);
    let has_stop = reader.flag("stop time")?;
    let stop = reader.f64()?;
    let interface_code = reader.u8()?;
    let interface = Interface::from_code(interface_code)
        .ok_or_else(|| format!("interface code {interface_code} is unknown"))?;
    let sampled_until = reader.f64()?;
    let running = if reader.flag("running")? {
        let kind_code = reader.u8()?;
        let kind = ModelKind::from_code(i32::from(kind_code))
            .ok_or_else(|| format!("model kind {kind_code} is unknown"))?;
        let count = usize::from(reader.u8()?);
        let words = (0..count)
            .map(|_| reader.f64())
            .collect::<Result<Vec<_>, _>>()?;
        let friction =
            Friction::new(fs, fd).map_err(|e| format!("the saved friction is invalid: {e}"))?;
        let valve = Valve::restore(kind, &words)
            .ok_or_else(|| format!("the saved {} model state is invalid", kind.name()))?;
        Some(InitialisedValve::new(friction, valve))
    } else {
        None
    };
    if !reader.bytes.is_empty() {
        return Err(format!(
            "{} unexpected bytes after the state",
            reader.bytes.len()
        ));
    }
    // Without its flag the stop time is written as 0: anything else is not this FMU's writing.
    if !has_stop && stop.to_bits() != 0 {
        return Err("a stop time is present though its flag says there is none".into());
    }
    if !time.is_finite() || !sampled_until.is_finite() || (has_stop && !stop.is_finite()) {
        return Err("the saved time is not finite".into());
    }
    if !(op_slope.is_finite() && ts.is_finite() && ts >= 0.0) {
        return Err(format!(
            "the saved dOP/dt = {op_slope} or Ts = {ts} is not a valid value"
        ));
    }
    if ModelKind::from_code(model).is_none() {
        return Err(format!("the saved model parameter {model} is not a model"));
    }
    use Mode::*;
    if mode == Fatal
        || (running.is_some()
            != matches!(
                mode,
                StepComplete | EventMode | ContinuousTimeMode | Terminated
            ))
    {
        return Err(format!(
            "the saved machine state {mode} does not fit the saved valve"
        ));
    }
    let of_interface = match mode {
        StepComplete => Some(Interface::CoSimulation),
        EventMode | ContinuousTimeMode => Some(Interface::ModelExchange),
        _ => None,
    };
    if of_interface.is_some_and(|i| i != interface) {
        return Err(format!(
            "the saved machine state {mode} is not one of {interface}"
        ));
    }
    Ok(State {
        mode,
        fs,
        fd,
        model,
        op,
        op_slope,
        ts,
        time,
        stop_time: StopTime::new(has_stop.then_some(stop)),
        running,
        interface,
        sampled_until,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::instance::Instance;
    use crate::interface::variables::vr;

    fn stepped() -> State {
        let mut instance = Instance::new();
        instance.setup_experiment(0.0, Some(5.0)).unwrap();
        instance.enter_initialization_mode().unwrap();
        instance.set_integers(&[vr::MODEL], &[4]).unwrap();
        instance.exit_initialization_mode().unwrap();
        for (k, op) in [10.0, 40.0, 45.0].into_iter().enumerate() {
            instance.set_reals(&[vr::OP], &[op]).unwrap();
            instance.do_step(k as f64 * 0.01, 0.01, |_| {}).unwrap();
        }
        instance.snapshot()
    }

    #[test]
    fn round_trips_every_state() {
        let state = stepped();
        assert_eq!(from_bytes(&to_bytes(&state)), Ok(state));
        let fresh = Instance::new().snapshot();
        assert_eq!(from_bytes(&to_bytes(&fresh)), Ok(fresh));
    }

    #[test]
    fn rejects_truncated_corrupt_and_foreign_bytes() {
        let bytes = to_bytes(&stepped());
        for len in 0..bytes.len() {
            assert!(from_bytes(&bytes[..len]).is_err(), "truncated to {len}");
        }
        for i in 0..bytes.len() {
            let mut flipped = bytes.clone();
            flipped[i] ^= 0x40;
            assert!(from_bytes(&flipped).is_err(), "byte {i} flipped");
        }
        assert!(from_bytes(b"not a state at all, just some text").is_err());
    }

    #[test]
    fn a_stop_time_without_its_flag_is_refused() {
        // Found by the fuzzer: such bytes read back as a state that writes other bytes.
        let bytes = to_bytes(&Instance::new().snapshot());
        let body_start = 8 + 2 + 16 + 4;
        let stop_at = body_start + 1 + 4 + 6 * 8 + 1;
        let mut body = bytes[body_start..bytes.len() - 8].to_vec();
        body[stop_at - body_start..stop_at - body_start + 8].copy_from_slice(&1.0f64.to_le_bytes());
        assert!(from_bytes(&frame(&body)).is_err());
        assert_eq!(frame(&bytes[body_start..bytes.len() - 8]), bytes);
    }
}
