//! FMU states (fmi2GetFMUstate and friends) and their serialized form.
//!
//! The byte format, version 2, little endian:
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `FBLGSTAT` |
//! | 2 | format version |
//! | 38 | the GUID of the interface that wrote it |
//! | 8 x 11 | a, b, L0, k_s, g, mass, load, time, stopTime (NaN: none), d(mass)/dt, d(load)/dt |
//! | 4 x 5 | forceLaw, interface (0 ME, 1 CS), state machine state, last fmi2DoStep status, flags |
//! | 8 x 2 | warm start: cos^2 and sin^2 of the last equilibrium angle (NaN: none) |
//! | 8 x 12 + 1 | the outputs and `overloaded` |
//! | 8 | FNV-1a 64 checksum of everything before it |
//!
//! Deserializing checks length, magic, version, GUID and checksum before it
//! reads a value, and rebuilds the gear from the parameters (checking them
//! again), so no byte string can put the instance into a state it could not
//! have reached through the API.

use crate::instance::{Kind, State};
use crate::model::{Model, Outputs};
use crate::types::fmi2Status;
use crate::vars::GUID;
use landing_gear_model::{Gear, Warm};

const MAGIC: &[u8; 8] = b"FBLGSTAT";
const VERSION: u16 = 2;
/// Marks a live snapshot behind an `fmi2FMUstate` pointer.
pub const SNAPSHOT_MAGIC: u64 = 0x4c47_5354_4154_0001;

#[derive(Clone, Debug)]
pub struct Snapshot {
    pub magic: u64,
    pub model: Model,
    pub time: f64,
    pub stop_time: Option<f64>,
    pub state: State,
    /// The interface of the instance it was taken from: a state machine state of
    /// one interface means nothing in the other.
    pub kind: Kind,
    pub last_step_status: fmi2Status,
    pub overload_reported: bool,
}

const FLAG_GEAR: u32 = 1;
const FLAG_DIRTY: u32 = 2;
const FLAG_WARN_ON_OVERLOAD: u32 = 4;
const FLAG_OVERLOAD_REPORTED: u32 = 8;

pub const SERIALIZED_SIZE: usize = 8 + 2 + 38 + 8 * 11 + 4 * 5 + 8 * 2 + 8 * 12 + 1 + 8;

fn kind_code(kind: Kind) -> u32 {
    match kind {
        Kind::ModelExchange => 0,
        Kind::CoSimulation => 1,
    }
}

pub fn checksum(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

impl Snapshot {
    pub fn serialize(&self) -> Vec<u8> {
        let m = &self.model;
        let o = &m.outputs;
        let mut out = Vec::with_capacity(SERIALIZED_SIZE);
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&VERSION.to_le_bytes());
        out.extend_from_slice(GUID.as_bytes());
        for x in [
            m.a,
            m.b,
            m.l0,
            m.k_s,
            m.g,
            m.mass,
            m.load,
            self.time,
            self.stop_time.unwrap_or(f64::NAN),
            m.mass_rate,
            m.load_rate,
        ] {
            out.extend_from_slice(&x.to_le_bytes());
        }
        let flags = [
            (m.gear.is_some(), FLAG_GEAR),
            (m.dirty, FLAG_DIRTY),
            (m.warn_on_overload, FLAG_WARN_ON_OVERLOAD),
            (self.overload_reported, FLAG_OVERLOAD_REPORTED),
        ]
        .into_iter()
        .filter_map(|(on, flag)| on.then_some(flag))
        .sum::<u32>();
        for x in [
            m.force_law as u32,
            kind_code(self.kind),
            self.state as u32,
            self.last_step_status,
            flags,
        ] {
            out.extend_from_slice(&x.to_le_bytes());
        }
        let (c2, s2) = m.last_warm.map_or((f64::NAN, f64::NAN), Warm::trig_squares);
        out.extend_from_slice(&c2.to_le_bytes());
        out.extend_from_slice(&s2.to_le_bytes());
        for x in [
            o.vertical_load,
            o.deflection,
            o.height,
            o.alpha,
            o.beta,
            o.theta3,
            o.theta4,
            o.spring_length,
            o.spring_force,
            o.stiffness,
            o.capacity,
            o.load_ratio,
        ] {
            out.extend_from_slice(&x.to_le_bytes());
        }
        out.push(u8::from(o.overloaded));
        let sum = checksum(&out);
        out.extend_from_slice(&sum.to_le_bytes());
        debug_assert_eq!(out.len(), SERIALIZED_SIZE);
        out
    }

    pub fn deserialize(bytes: &[u8]) -> Result<Snapshot, String> {
        if bytes.is_empty() {
            return Err("the serialized FMU state is empty".into());
        }
        if bytes.len() < MAGIC.len() || &bytes[..MAGIC.len()] != MAGIC {
            return Err(
                "these bytes are not a serialized state of FourBarLandingGear (wrong magic)".into(),
            );
        }
        if bytes.len() >= 10 {
            let version = u16::from_le_bytes([bytes[8], bytes[9]]);
            if version != VERSION {
                return Err(format!("serialized state format version {version} is not supported (this FMU reads version {VERSION})"));
            }
        }
        if bytes.len() != SERIALIZED_SIZE {
            return Err(format!(
                "the serialized state has {} bytes, expected {SERIALIZED_SIZE}: truncated or padded",
                bytes.len()
            ));
        }
        let (body, tail) = bytes.split_at(SERIALIZED_SIZE - 8);
        let stored = u64::from_le_bytes(tail.try_into().map_err(|_| "checksum field")?);
        if checksum(body) != stored {
            return Err(
                "the serialized state's checksum does not match: the bytes are corrupted".into(),
            );
        }
        let guid = &body[10..48];
        if guid != GUID.as_bytes() {
            return Err(format!(
                "the serialized state comes from another interface (GUID {}), not {GUID}",
                String::from_utf8_lossy(guid)
            ));
        }
        let mut r = Reader { bytes: &body[48..] };
        let mut f = [0.0; 11];
        for x in &mut f {
            *x = r.f64();
        }
        let [force_law, kind, state, last_step_status, flags] =
            [r.u32(), r.u32(), r.u32(), r.u32(), r.u32()];
        let (warm_c2, warm_s2) = (r.f64(), r.f64());
        let mut o = [0.0; 12];
        for x in &mut o {
            *x = r.f64();
        }
        let overloaded = r.u8() != 0;
        let state = State::from_code(state)
            .ok_or_else(|| format!("invalid state machine state {state}"))?;
        let kind = [Kind::ModelExchange, Kind::CoSimulation]
            .into_iter()
            .find(|&k| kind_code(k) == kind)
            .ok_or_else(|| format!("invalid interface code {kind}"))?;
        let mut model = Model::new();
        (
            model.a, model.b, model.l0, model.k_s, model.g, model.mass, model.load,
        ) = (f[0], f[1], f[2], f[3], f[4], f[5], f[6]);
        model.force_law = force_law as i32;
        (model.mass_rate, model.load_rate) = (f[9], f[10]);
        model.last_warm = Warm::from_trig_squares(warm_c2, warm_s2);
        model.dirty = flags & FLAG_DIRTY != 0;
        model.warn_on_overload = flags & FLAG_WARN_ON_OVERLOAD != 0;
        model.outputs = Outputs {
            vertical_load: o[0],
            deflection: o[1],
            height: o[2],
            alpha: o[3],
            beta: o[4],
            theta3: o[5],
            theta4: o[6],
            spring_length: o[7],
            spring_force: o[8],
            stiffness: o[9],
            capacity: o[10],
            load_ratio: o[11],
            overloaded,
        };
        if flags & FLAG_GEAR != 0 {
            let params = model.params()?;
            model.gear = Some(
                Gear::new(params)
                    .map_err(|e| format!("the serialized parameters are invalid: {e}"))?,
            );
        }
        for (name, x) in [
            ("mass", model.mass),
            ("load", model.load),
            ("time", f[7]),
            ("d(mass)/dt", f[9]),
            ("d(load)/dt", f[10]),
        ] {
            if !x.is_finite() {
                return Err(format!("the serialized {name} = {x} is not finite"));
            }
        }
        Ok(Snapshot {
            magic: SNAPSHOT_MAGIC,
            model,
            time: f[7],
            stop_time: f[8].is_finite().then_some(f[8]),
            state,
            kind,
            last_step_status,
            overload_reported: flags & FLAG_OVERLOAD_REPORTED != 0,
        })
    }
}

/// Reads fixed-size fields; the length was checked before, so it never runs out.
struct Reader<'a> {
    bytes: &'a [u8],
}

impl Reader<'_> {
    fn take<const N: usize>(&mut self) -> [u8; N] {
        let mut out = [0u8; N];
        let n = N.min(self.bytes.len());
        out[..n].copy_from_slice(&self.bytes[..n]);
        self.bytes = &self.bytes[n..];
        out
    }
    fn f64(&mut self) -> f64 {
        f64::from_le_bytes(self.take())
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes(self.take())
    }
    fn u8(&mut self) -> u8 {
        self.take::<1>()[0]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn snapshot() -> Snapshot {
        let mut model = Model::new();
        model.initialize().unwrap();
        Snapshot {
            magic: SNAPSHOT_MAGIC,
            model,
            time: 1.5,
            stop_time: None,
            state: State::StepComplete,
            kind: Kind::CoSimulation,
            last_step_status: 0,
            overload_reported: false,
        }
    }

    #[test]
    fn round_trip_keeps_every_field() {
        let s = snapshot();
        let bytes = s.serialize();
        assert_eq!(bytes.len(), SERIALIZED_SIZE);
        let back = Snapshot::deserialize(&bytes).unwrap();
        assert_eq!(back.serialize(), bytes);
        assert_eq!(back.model.outputs(), s.model.outputs());
        assert_eq!(back.time, 1.5);
    }

    #[test]
    fn every_state_of_both_interfaces_round_trips() {
        for &state in State::ALL {
            for kind in [Kind::ModelExchange, Kind::CoSimulation] {
                let s = Snapshot {
                    state,
                    kind,
                    ..snapshot()
                };
                let back = Snapshot::deserialize(&s.serialize())
                    .unwrap_or_else(|e| panic!("{state:?} {kind:?}: {e}"));
                assert_eq!((back.state, back.kind), (state, kind));
            }
        }
    }

    #[test]
    fn every_single_bit_flip_and_every_truncation_is_refused() {
        let bytes = snapshot().serialize();
        for i in 0..bytes.len() {
            for bit in 0..8 {
                let mut b = bytes.clone();
                b[i] ^= 1 << bit;
                assert!(
                    Snapshot::deserialize(&b).is_err(),
                    "flip of bit {bit} in byte {i} accepted"
                );
            }
        }
        for n in 0..bytes.len() {
            assert!(
                Snapshot::deserialize(&bytes[..n]).is_err(),
                "truncation to {n} accepted"
            );
        }
        let mut longer = bytes.clone();
        longer.push(0);
        assert!(Snapshot::deserialize(&longer).is_err());
    }

    #[test]
    fn foreign_and_future_states_are_named() {
        let bytes = snapshot().serialize();
        let mut other_version = bytes.clone();
        other_version[8] = 3;
        assert!(Snapshot::deserialize(&other_version)
            .unwrap_err()
            .contains("version 3"));
        let mut foreign = bytes.clone();
        foreign[11] ^= 1;
        let sum = checksum(&foreign[..SERIALIZED_SIZE - 8]);
        foreign[SERIALIZED_SIZE - 8..].copy_from_slice(&sum.to_le_bytes());
        assert!(Snapshot::deserialize(&foreign)
            .unwrap_err()
            .contains("another interface"));
        assert!(Snapshot::deserialize(b"PK\x03\x04 zip file")
            .unwrap_err()
            .contains("wrong magic"));
        assert!(Snapshot::deserialize(&[]).unwrap_err().contains("empty"));
    }
}
