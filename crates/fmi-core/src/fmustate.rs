//! FMU states (fmi2GetFMUstate and friends) and their serialized form: the
//! layer's frame around the model's payload.
//!
//! The byte format, frame version 3, little endian (versions 1 and 2, whose payloads
//! held the model's input derivatives, are refused):
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `FMI2STAT` |
//! | 2 | frame version |
//! | 2 | the version of the model's hidden part (`Model::STATE_VERSION`) |
//! | 38 | the GUID of the interface that wrote it |
//! | 4 x 4 | interface (0 ME, 1 CS), state machine state, last fmi2DoStep status, reported conditions |
//! | 8 x 2 | time, stopTime (NaN: none) |
//! | 4 | payload length n |
//! | n | the payload: the layer's part, then the model's hidden state |
//! | 8 | FNV-1a 64 checksum of everything before it |
//!
//! The layer's part walks the variable table (which the GUID pins down): every
//! parameter and input in declaration order (Real as f64, Integer as i32,
//! Boolean as u32 0 or 1), then the continuous states, then the Real inputs'
//! derivatives. The model adds only what the table cannot see (`Model::write_hidden`).
//!
//! Deserializing checks length, magic, versions, GUID and checksum before it
//! reads a value; then it builds a fresh model and sets each parameter, input and
//! state through the model's own setters, with the checks the API applies, and the
//! model checks its hidden state against them: no byte string can put the
//! instance into a state it could not have reached through the API.

use crate::calls::State;
use crate::inputs::{real_inputs, InputRates};
use crate::instance::Kind;
use crate::model::{Model, ModelError};
use crate::status::Status;
use crate::vars::{Causality, VarInfo, VarType, Variability, Variable};

const MAGIC: &[u8; 8] = b"FMI2STAT";
const FRAME_VERSION: u16 = 3;
const GUID_LEN: usize = 38;
/// Where the payload begins.
pub const HEADER: usize = 8 + 2 + 2 + GUID_LEN + 4 * 4 + 8 * 2 + 4;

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
    pub inputs: InputRates,
    pub time: f64,
    pub stop_time: Option<f64>,
    pub state: State,
    /// The interface of the instance it was taken from: a state machine state of
    /// one interface means nothing in the other.
    pub kind: Kind,
    pub last_step_status: Status,
    /// The conditions as the host last heard of them.
    pub reported: u32,
}

impl<M: Model> Snapshot<M> {
    /// Marks a live snapshot of this model behind an `fmi2FMUstate` pointer.
    pub const MAGIC: u64 = fnv1a64(M::Var::GUID.as_bytes(), 0x4c47_5354_4154_0002);

    pub fn serialize(&self) -> Vec<u8> {
        self.serialize_for(M::Var::GUID)
    }

    pub fn deserialize(bytes: &[u8]) -> Result<Snapshot<M>, ModelError> {
        Self::deserialize_for(bytes, M::Var::GUID)
    }

    /// The frame with `id` in the GUID's place: FMI 3.0 writes its
    /// instantiation token there (the same 38-character form).
    pub fn serialize_for(&self, id: &str) -> Vec<u8> {
        assert_eq!(id.len(), GUID_LEN, "an interface id is a 38-character GUID");
        let mut payload = Vec::new();
        write_model(&self.model, &self.inputs, &mut payload);
        let mut out = Vec::with_capacity(HEADER + payload.len() + 8);
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&FRAME_VERSION.to_le_bytes());
        out.extend_from_slice(&M::STATE_VERSION.to_le_bytes());
        out.extend_from_slice(id.as_bytes());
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

    pub fn deserialize_for(bytes: &[u8], id: &str) -> Result<Snapshot<M>, ModelError> {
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
        if guid != id.as_bytes() {
            return Err(format!(
                "the serialized state comes from another interface (GUID {}), not {id}",
                String::from_utf8_lossy(guid),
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
        let (model, inputs) = read_model::<M>(&mut r)?;
        if !r.is_empty() {
            return Err("the serialized model state has bytes left over".into());
        }
        Ok(Snapshot {
            magic: Self::MAGIC,
            model,
            inputs,
            time,
            stop_time: stop_time.is_finite().then_some(stop_time),
            state,
            kind,
            last_step_status,
            reported,
        })
    }
}

/// The variables an FMU state holds: what the host can set (a constant cannot be).
pub fn in_state<V>(v: &VarInfo<V>) -> bool {
    matches!(v.causality, Causality::Parameter | Causality::Input)
        && v.variability != Variability::Constant
        && v.ty != VarType::String
}

/// The payload: the parameters and inputs, the continuous states, the inputs'
/// derivatives, the hidden state.
fn write_model<M: Model>(m: &M, inputs: &InputRates, out: &mut Vec<u8>) {
    for v in M::Var::TABLE.iter().filter(|v| in_state(v)) {
        match v.ty {
            VarType::Real => out.put_f64(m.get_real(v.var).unwrap_or(f64::NAN)),
            VarType::Integer => out.put_u32(m.get_integer(v.var).unwrap_or(0) as u32),
            _ => out.put_u32(u32::from(m.get_boolean(v.var).unwrap_or(false))),
        }
    }
    let mut x = vec![0.0; M::Var::CAPABILITIES.number_of_continuous_states];
    m.continuous_states(&mut x);
    for &x in x.iter().chain(inputs.rates()) {
        out.put_f64(x);
    }
    m.write_hidden(out);
}

/// A fresh model with the payload's values set through the model's setters.
fn read_model<M: Model>(r: &mut StateReader) -> Result<(M, InputRates), ModelError> {
    let mut m = M::instantiated();
    for v in M::Var::TABLE.iter().filter(|v| in_state(v)) {
        let refused = |e: ModelError| format!("the serialized {} is refused: {e}", v.name);
        match v.ty {
            VarType::Real => {
                let x = r.f64();
                v.admit_real(x).map_err(refused)?;
                m.set_real(v.var, x).map_err(refused)?
            }
            VarType::Integer => {
                let x = r.u32() as i32;
                v.admit_integer(x).map_err(refused)?;
                m.set_integer(v.var, x).map_err(refused)?
            }
            _ => match r.u32() {
                b @ (0 | 1) => m.set_boolean(v.var, b == 1).map_err(refused)?,
                b => return Err(format!("the serialized {} = {b} is not a Boolean", v.name)),
            },
        }
    }
    let x: Vec<f64> = (0..M::Var::CAPABILITIES.number_of_continuous_states)
        .map(|_| r.f64())
        .collect();
    if let Some(bad) = x.iter().position(|v| !v.is_finite()) {
        return Err(format!(
            "the serialized x[{bad}] = {} is not finite",
            x[bad]
        ));
    }
    if !x.is_empty() {
        m.set_continuous_states(&x)
            .map_err(|e| format!("the serialized continuous states are refused: {e}"))?;
    }
    let mut inputs = InputRates::held::<M::Var>();
    for v in real_inputs::<M::Var>() {
        let rate = r.f64();
        if rate != 0.0 {
            inputs
                .set(v.var, 1, rate)
                .map_err(|e| format!("the serialized d({})/dt is refused: {e}", v.name))?;
        }
    }
    m.read_hidden(r)
        .map_err(|e| format!("the serialized state of the model is refused: {e}"))?;
    Ok((m, inputs))
}

/// For tests that forge states: the checksum of `bytes` made right again.
pub fn reseal(bytes: &mut [u8]) {
    let n = bytes.len().saturating_sub(8);
    let sum = checksum(&bytes[..n]);
    bytes[n..].copy_from_slice(&sum.to_le_bytes());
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
