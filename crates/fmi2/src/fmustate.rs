//! FMU states (fmi2GetFMUstate and friends) and their serialized form: the
//! layer's frame around the model's payload.
//!
//! The byte format, frame version 1, little endian:
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `FMI2STAT` |
//! | 2 | frame version |
//! | 2 | the model's payload version (`Model::STATE_VERSION`) |
//! | 38 | the GUID of the interface that wrote it |
//! | 4 x 4 | interface (0 ME, 1 CS), state machine state, last fmi2DoStep status, reported conditions |
//! | 8 x 2 | time, stopTime (NaN: none) |
//! | 4 | payload length n |
//! | n | the model's payload (`Model::write_state`) |
//! | 8 | FNV-1a 64 checksum of everything before it |
//!
//! Deserializing checks length, magic, versions, GUID and checksum before it
//! reads a value, and the model checks its values again, so no byte string can
//! put the instance into a state it could not have reached through the API.

use crate::calls::State;
use crate::instance::Kind;
use crate::model::{Model, ModelError};
use crate::types::fmi2Status;
use crate::vars::Variable;

const MAGIC: &[u8; 8] = b"FMI2STAT";
const FRAME_VERSION: u16 = 1;
const GUID_LEN: usize = 38;
const HEADER: usize = 8 + 2 + 2 + GUID_LEN + 4 * 4 + 8 * 2 + 4;

/// FNV-1a 64 of `bytes` from `basis`; also the per-model magic numbers.
pub const fn fnv1a64(bytes: &[u8], basis: u64) -> u64 {
    let mut h = basis;
    let mut i = 0;
    while i < bytes.len() {
        h ^= bytes[i] as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
        i += 1;
    }
    h
}

pub fn checksum(bytes: &[u8]) -> u64 {
    fnv1a64(bytes, 0xcbf2_9ce4_8422_2325)
}

#[derive(Clone, Debug)]
pub struct Snapshot<M: Model> {
    pub magic: u64,
    pub model: M,
    pub time: f64,
    pub stop_time: Option<f64>,
    pub state: State,
    /// The interface of the instance it was taken from: a state machine state of
    /// one interface means nothing in the other.
    pub kind: Kind,
    pub last_step_status: fmi2Status,
    /// The conditions as the host last heard of them.
    pub reported: u32,
}

impl<M: Model> Snapshot<M> {
    /// Marks a live snapshot of this model behind an `fmi2FMUstate` pointer.
    pub const MAGIC: u64 = fnv1a64(M::Var::GUID.as_bytes(), 0x4c47_5354_4154_0002);

    pub fn serialize(&self) -> Vec<u8> {
        let mut payload = Vec::new();
        self.model.write_state(&mut payload);
        let mut out = Vec::with_capacity(HEADER + payload.len() + 8);
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&FRAME_VERSION.to_le_bytes());
        out.extend_from_slice(&M::STATE_VERSION.to_le_bytes());
        out.extend_from_slice(M::Var::GUID.as_bytes());
        for x in [
            self.kind.code(),
            self.state as u32,
            self.last_step_status,
            self.reported,
        ] {
            out.extend_from_slice(&x.to_le_bytes());
        }
        for x in [self.time, self.stop_time.unwrap_or(f64::NAN)] {
            out.extend_from_slice(&x.to_le_bytes());
        }
        let n = u32::try_from(payload.len()).expect("a model payload fits in 4 GiB");
        out.extend_from_slice(&n.to_le_bytes());
        out.extend_from_slice(&payload);
        let sum = checksum(&out);
        out.extend_from_slice(&sum.to_le_bytes());
        out
    }

    pub fn deserialize(bytes: &[u8]) -> Result<Snapshot<M>, ModelError> {
        let model = M::Var::MODEL_IDENTIFIER;
        if bytes.is_empty() {
            return Err("the serialized FMU state is empty".into());
        }
        if bytes.len() < MAGIC.len() || &bytes[..MAGIC.len()] != MAGIC {
            return Err(format!(
                "these bytes are not a serialized state of {model} (wrong magic)"
            ));
        }
        if bytes.len() >= 12 {
            let frame = u16::from_le_bytes([bytes[8], bytes[9]]);
            let payload = u16::from_le_bytes([bytes[10], bytes[11]]);
            if (frame, payload) != (FRAME_VERSION, M::STATE_VERSION) {
                return Err(format!(
                    "serialized state format version {frame}.{payload} is not supported (this FMU reads version {FRAME_VERSION}.{})",
                    M::STATE_VERSION
                ));
            }
        }
        if bytes.len() < HEADER + 8 {
            return Err(format!(
                "the serialized state has {} bytes, fewer than its header: truncated",
                bytes.len()
            ));
        }
        let n = u32::from_le_bytes(bytes[HEADER - 4..HEADER].try_into().map_err(|_| "length")?)
            as usize;
        if bytes.len() != HEADER + n + 8 {
            return Err(format!(
                "the serialized state has {} bytes, expected {}: truncated or padded",
                bytes.len(),
                HEADER.saturating_add(n).saturating_add(8)
            ));
        }
        let (body, tail) = bytes.split_at(bytes.len() - 8);
        let stored = u64::from_le_bytes(tail.try_into().map_err(|_| "checksum field")?);
        if checksum(body) != stored {
            return Err(
                "the serialized state's checksum does not match: the bytes are corrupted".into(),
            );
        }
        let guid = &body[12..12 + GUID_LEN];
        if guid != M::Var::GUID.as_bytes() {
            return Err(format!(
                "the serialized state comes from another interface (GUID {}), not {}",
                String::from_utf8_lossy(guid),
                M::Var::GUID
            ));
        }
        let mut r = StateReader::new(&body[12 + GUID_LEN..]);
        let [kind, state, last_step_status, reported] = [r.u32(), r.u32(), r.u32(), r.u32()];
        let (time, stop_time) = (r.f64(), r.f64());
        let _payload_length = r.u32();
        let kind = Kind::from_code(kind).ok_or_else(|| format!("invalid interface code {kind}"))?;
        let state = State::from_code(state)
            .ok_or_else(|| format!("invalid state machine state {state}"))?;
        if !time.is_finite() {
            return Err(format!("the serialized time = {time} is not finite"));
        }
        let model = M::read_state(&mut r)?;
        if !r.is_empty() {
            return Err("the serialized model state has bytes left over".into());
        }
        Ok(Snapshot {
            magic: Self::MAGIC,
            model,
            time,
            stop_time: stop_time.is_finite().then_some(stop_time),
            state,
            kind,
            last_step_status,
            reported,
        })
    }
}

/// Writes the fields of a payload.
pub trait StateWriter {
    fn put_f64(&mut self, x: f64);
    fn put_u32(&mut self, x: u32);
}

impl StateWriter for Vec<u8> {
    fn put_f64(&mut self, x: f64) {
        self.extend_from_slice(&x.to_le_bytes());
    }
    fn put_u32(&mut self, x: u32) {
        self.extend_from_slice(&x.to_le_bytes());
    }
}

/// Reads fixed-size fields; past the end it reads zeros, and [`StateReader::is_empty`]
/// together with the frame's length check tells a short payload.
pub struct StateReader<'a> {
    bytes: &'a [u8],
    short: bool,
}

impl<'a> StateReader<'a> {
    pub fn new(bytes: &'a [u8]) -> StateReader<'a> {
        StateReader {
            bytes,
            short: false,
        }
    }

    fn take<const N: usize>(&mut self) -> [u8; N] {
        let mut out = [0u8; N];
        let n = N.min(self.bytes.len());
        self.short |= n < N;
        out[..n].copy_from_slice(&self.bytes[..n]);
        self.bytes = &self.bytes[n..];
        out
    }

    pub fn f64(&mut self) -> f64 {
        f64::from_le_bytes(self.take())
    }

    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes(self.take())
    }

    /// Every byte read, and none missing.
    pub fn is_empty(&self) -> bool {
        self.bytes.is_empty() && !self.short
    }
}
