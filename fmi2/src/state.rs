//! The FMU state (fmi2GetFMUstate and friends) and its serialized form.
//!
//! The whole state of an instance is one plain struct, so an FMU state is a copy of it, and
//! restoring one is a copy back: bit for bit, across instances of the same FMU.
//!
//! Serialized format, version 1, all numbers little-endian:
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `OCUFMUST` |
//! | 4 | format version (u32) |
//! | 4 + n | GUID length (u32) and its UTF-8 bytes |
//! | 4 | interface, phase, last step status, stop time defined (u8 each) |
//! | 16 | time, stop time (f64) |
//! | 4 + 8·k | number of model values (u32) and the values (f64), see [`crate::Model::save`] |
//! | 8 | FNV-1a 64 checksum of everything before it |
//!
//! Reading checks each part (length, magic, version, GUID, enum codes, value count, checksum) and
//! then the contents (finite times, a phase of the right interface, every value within the bounds
//! its variable admits), so a truncated, corrupted, forged or foreign buffer is refused and
//! changes nothing.

use crate::Model;
use crate::instance::{Interface, Phase, Status};

/// Leading bytes of every serialized FMU state.
pub const MAGIC: [u8; 8] = *b"OCUFMUST";
/// Version of the serialized format.
pub const FORMAT_VERSION: u32 = 1;

/// Everything of an instance that an FMU state holds.
#[derive(Clone, Debug)]
pub struct Snapshot<M> {
    /// Interface of the instance it was taken from.
    pub interface: Interface,
    /// State-machine state.
    pub phase: Phase,
    /// Time, s.
    pub time: f64,
    /// stopTime of fmi2SetupExperiment, if defined.
    pub stop_time: Option<f64>,
    /// The model.
    pub model: M,
    /// Status of the last fmi2DoStep.
    pub last_step_status: Status,
}

/// Why a serialized state was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StateError {
    /// Shorter than the data it announces.
    #[error("truncated: {0}")]
    Truncated(&'static str),
    /// Not an FMU state of this project.
    #[error("not a serialized FMU state of this FMU (bad magic bytes)")]
    BadMagic,
    /// A format this build cannot read.
    #[error("format version {found}, this FMU reads version {FORMAT_VERSION}")]
    Version {
        /// The version in the buffer.
        found: u32,
    },
    /// From another FMU (or another build of its interface).
    #[error("state of a different FMU: GUID {found}, this FMU is {expected}")]
    ForeignGuid {
        /// GUID in the buffer.
        found: String,
        /// This FMU's GUID.
        expected: &'static str,
    },
    /// Checksum mismatch, or invalid contents.
    #[error("corrupted: {0}")]
    Corrupted(String),
}

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |hash, byte| {
        (hash ^ u64::from(*byte)).wrapping_mul(0x0100_0000_01b3)
    })
}

fn interface_code(interface: Interface) -> u8 {
    match interface {
        Interface::ModelExchange => 0,
        Interface::CoSimulation => 1,
    }
}

fn phase_code(phase: Phase) -> u8 {
    Phase::ALL.iter().position(|p| *p == phase).expect("listed") as u8
}

fn status_code(status: Status) -> u8 {
    Status::ALL
        .iter()
        .position(|s| *s == status)
        .expect("listed") as u8
}

impl<M: Model> Snapshot<M> {
    /// The serialized bytes.
    pub fn serialize(&self) -> Vec<u8> {
        let guid = M::info().guid.as_bytes();
        let mut values = Vec::new();
        self.model.save(&mut values);
        let mut out = Vec::with_capacity(64 + guid.len() + 8 * values.len());
        out.extend_from_slice(&MAGIC);
        out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
        out.extend_from_slice(guid);
        out.push(interface_code(self.interface));
        out.push(phase_code(self.phase));
        out.push(status_code(self.last_step_status));
        out.push(u8::from(self.stop_time.is_some()));
        out.extend_from_slice(&self.time.to_le_bytes());
        out.extend_from_slice(&self.stop_time.unwrap_or(0.0).to_le_bytes());
        out.extend_from_slice(&(values.len() as u32).to_le_bytes());
        for value in &values {
            out.extend_from_slice(&value.to_le_bytes());
        }
        let checksum = fnv1a(&out);
        out.extend_from_slice(&checksum.to_le_bytes());
        out
    }

    /// Reads serialized bytes back; any inconsistency is an error and nothing is built.
    pub fn deserialize(bytes: &[u8]) -> Result<Self, StateError> {
        let mut reader = Reader { bytes, at: 0 };
        if reader.take(8, "magic")? != MAGIC {
            return Err(StateError::BadMagic);
        }
        let version = reader.u32("format version")?;
        if version != FORMAT_VERSION {
            return Err(StateError::Version { found: version });
        }
        let guid_len = reader.u32("GUID length")? as usize;
        let guid = reader.take(guid_len, "GUID")?;
        let expected = M::info().guid;
        if guid != expected.as_bytes() {
            return Err(StateError::ForeignGuid {
                found: String::from_utf8_lossy(guid).into_owned(),
                expected,
            });
        }
        let codes = reader.take(4, "state codes")?;
        let (interface, phase, status, stop_defined) = (codes[0], codes[1], codes[2], codes[3]);
        let time = reader.f64("time")?;
        let stop_time = reader.f64("stop time")?;
        let count = reader.u32("value count")? as usize;
        let mut expected_values = Vec::new();
        M::new().save(&mut expected_values);
        if count != expected_values.len() {
            return Err(StateError::Corrupted(format!(
                "{count} model values, this FMU has {}",
                expected_values.len()
            )));
        }
        let mut values = Vec::with_capacity(count);
        for _ in 0..count {
            values.push(reader.f64("model values")?);
        }
        let body_len = reader.at;
        let checksum = u64::from_le_bytes(reader.take(8, "checksum")?.try_into().expect("8"));
        if reader.at != bytes.len() {
            return Err(StateError::Corrupted(format!(
                "{} trailing bytes",
                bytes.len() - reader.at
            )));
        }
        if checksum != fnv1a(&bytes[..body_len]) {
            return Err(StateError::Corrupted("checksum mismatch".to_owned()));
        }
        let interface = match interface {
            0 => Interface::ModelExchange,
            1 => Interface::CoSimulation,
            other => return Err(StateError::Corrupted(format!("interface code {other}"))),
        };
        let phase = *Phase::ALL
            .get(usize::from(phase))
            .ok_or_else(|| StateError::Corrupted(format!("phase code {phase}")))?;
        let last_step_status = *Status::ALL
            .get(usize::from(status))
            .ok_or_else(|| StateError::Corrupted(format!("status code {status}")))?;
        let stop_time = match stop_defined {
            0 => None,
            1 => Some(stop_time),
            other => return Err(StateError::Corrupted(format!("stop flag {other}"))),
        };
        if !time.is_finite() || stop_time.is_some_and(|stop| !stop.is_finite()) {
            return Err(StateError::Corrupted(format!(
                "time {time} or stop time {stop_time:?} is not finite"
            )));
        }
        let interface_phases: &[Phase] = match interface {
            Interface::CoSimulation => &[Phase::StepComplete],
            Interface::ModelExchange => &[Phase::EventMode, Phase::ContinuousTimeMode],
        };
        let shared_phases = [
            Phase::Instantiated,
            Phase::InitializationMode,
            Phase::Terminated,
            Phase::Error,
        ];
        if !interface_phases.contains(&phase) && !shared_phases.contains(&phase) {
            return Err(StateError::Corrupted(format!(
                "phase {phase} does not exist for {interface:?}"
            )));
        }
        let mut model = M::new();
        model.load(&values).map_err(StateError::Corrupted)?;
        Ok(Snapshot {
            interface,
            phase,
            time,
            stop_time,
            model,
            last_step_status,
        })
    }
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize, what: &'static str) -> Result<&'a [u8], StateError> {
        let end = self
            .at
            .checked_add(n)
            .filter(|end| *end <= self.bytes.len())
            .ok_or(StateError::Truncated(what))?;
        let slice = &self.bytes[self.at..end];
        self.at = end;
        Ok(slice)
    }

    fn u32(&mut self, what: &'static str) -> Result<u32, StateError> {
        Ok(u32::from_le_bytes(
            self.take(4, what)?.try_into().expect("4"),
        ))
    }

    fn f64(&mut self, what: &'static str) -> Result<f64, StateError> {
        Ok(f64::from_le_bytes(
            self.take(8, what)?.try_into().expect("8"),
        ))
    }
}
