//! The `/step` message's protobuf encoding, written into a buffer the writer reuses.
//!
//! The SDK's derive ([`foxglove::Encode`]) encodes each nested message into a vector of its
//! own before copying it out behind its length: seven allocations a step for [`Step`]. This
//! writes the same bytes with no allocation: every field through the SDK's own field encoder
//! ([`ProtobufField::write_tagged`]), every nested message behind the length the derive
//! computes ([`ProtobufField::encoded_len`], exact for a message that nests none, as every
//! part of a step is); only the field numbers (the order of the fields in
//! crates/record/src/messages.rs) are repeated here, and a test checks the bytes against the
//! derive's for every optional field present and absent.

use foxglove::protobuf::{ProtobufField, encode_varint};

use crate::messages::{
    Behaviour, Indicators, LearnerState, Pose, Reward, Sensors, Step, WheelCommand,
};

/// The wire type of a length-delimited field (a nested message).
const LENGTH_DELIMITED: u32 = 2;

/// `message`'s field `field`: its tag, its length, then `body`, which writes its fields.
fn nested<M: ProtobufField>(
    field: u32,
    message: &M,
    buf: &mut Vec<u8>,
    body: impl FnOnce(&M, &mut Vec<u8>),
) {
    encode_varint(u64::from((field << 3) | LENGTH_DELIMITED), buf);
    encode_varint(message.encoded_len() as u64, buf);
    body(message, buf);
}

fn sensors(m: &Sensors, buf: &mut Vec<u8>) {
    m.readings.write_tagged(1, buf);
    m.max.write_tagged(2, buf);
    m.detected.write_tagged(3, buf);
}

fn command(m: &WheelCommand, buf: &mut Vec<u8>) {
    m.left.write_tagged(1, buf);
    m.right.write_tagged(2, buf);
}

fn reward(m: &Reward, buf: &mut Vec<u8>) {
    m.value.write_tagged(1, buf);
    m.counted.write_tagged(2, buf);
}

fn behaviour(m: &Behaviour, buf: &mut Vec<u8>) {
    m.avoidance.write_tagged(1, buf);
    m.reflex.write_tagged(2, buf);
}

fn learner(m: &LearnerState, buf: &mut Vec<u8>) {
    m.name.write_tagged(1, buf);
    m.phase.write_tagged(2, buf);
    m.iterations.write_tagged(3, buf);
    m.updates.write_tagged(4, buf);
    m.explore.write_tagged(5, buf);
    m.q_value.write_tagged(6, buf);
    m.unit.write_tagged(7, buf);
}

fn indicators(m: &Indicators, buf: &mut Vec<u8>) {
    m.l_plus.write_tagged(1, buf);
    m.l_minus.write_tagged(2, buf);
    m.g.write_tagged(3, buf);
    m.distance_mm.write_tagged(4, buf);
    m.avoidance_moves.write_tagged(5, buf);
    m.steps.write_tagged(6, buf);
    m.positive.write_tagged(7, buf);
    m.negative.write_tagged(8, buf);
    m.encounters.write_tagged(9, buf);
}

fn pose(m: &Pose, buf: &mut Vec<u8>) {
    m.x_mm.write_tagged(1, buf);
    m.y_mm.write_tagged(2, buf);
    m.heading.write_tagged(3, buf);
}

/// `step` encoded as the derive encodes it, into `buf` (cleared first).
pub(crate) fn encode_step(step: &Step, buf: &mut Vec<u8>) {
    buf.clear();
    nested(1, &step.sensors, buf, sensors);
    nested(2, &step.command, buf, command);
    nested(3, &step.reward, buf, reward);
    nested(4, &step.behaviour, buf, behaviour);
    nested(5, &step.learner, buf, learner);
    nested(6, &step.indicators, buf, indicators);
    if let Some(p) = &step.pose {
        nested(7, p, buf, pose);
    }
}

#[cfg(test)]
mod tests {
    use foxglove::Encode;

    use super::*;

    fn step(reflex: Option<bool>, q: Option<f32>, unit: Option<u32>, pose: Option<Pose>) -> Step {
        Step {
            sensors: Sensors {
                readings: [0.0, 0.125, 1.0, 0.5, 0.0, 0.03, 0.9, 0.0],
                max: 1.0,
                detected: true,
            },
            command: WheelCommand {
                left: -4,
                right: 10,
            },
            reward: Reward {
                value: -1,
                counted: true,
            },
            behaviour: Behaviour {
                avoidance: 1,
                reflex,
            },
            learner: LearnerState {
                name: "som-qvec".into(),
                phase: "learning".into(),
                iterations: 300,
                updates: 1 << 40,
                explore: true,
                q_value: q,
                unit,
            },
            indicators: Indicators {
                l_plus: 0.25,
                l_minus: 0.0,
                g: 0.75,
                distance_mm: 1234.5,
                avoidance_moves: 0,
                steps: 5000,
                positive: 17,
                negative: 3,
                encounters: 200,
            },
            pose,
        }
    }

    #[test]
    fn the_bytes_are_the_derives() {
        let pose = Pose {
            x_mm: -12.5,
            y_mm: 300.0,
            heading: 3.1,
        };
        let mut buf = vec![0xAA; 7];
        for reflex in [None, Some(false), Some(true)] {
            for q in [None, Some(0.0), Some(-0.5)] {
                for unit in [None, Some(0), Some(624)] {
                    for pose in [None, Some(pose)] {
                        let m = step(reflex, q, unit, pose);
                        let mut derived = Vec::new();
                        m.encode(&mut derived).expect("encodes");
                        encode_step(&m, &mut buf);
                        assert_eq!(buf, derived, "{m:?}");
                    }
                }
            }
        }
        // Defaults (zeros, empty strings) too: the derive writes every field; and a nested
        // message of 128 bytes or more (a two-byte length), extremes of every integer.
        let mut m = step(None, None, None, None);
        m.learner.name.clear();
        m.command = WheelCommand { left: 0, right: 0 };
        let mut long = step(Some(true), Some(1.0), Some(u32::MAX), Some(pose));
        long.learner.name = "n".repeat(300);
        long.learner.updates = u64::MAX;
        long.command = WheelCommand {
            left: i32::MIN,
            right: i32::MAX,
        };
        long.reward.value = 1;
        long.indicators.encounters = u32::MAX;
        for m in [m, long] {
            let mut derived = Vec::new();
            m.encode(&mut derived).expect("encodes");
            encode_step(&m, &mut buf);
            assert_eq!(buf, derived, "{m:?}");
        }
    }
}
