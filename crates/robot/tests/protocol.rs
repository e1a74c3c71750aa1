//! Guards the Khepera I protocol: every command's formatting and parsing, every reply's
//! validation, and each error a garbled line can produce.

use khepera_robot::protocol::{
    COMMAND_NOT_FOUND, PROTOCOL_ERROR, reading_to_unit, unit_to_reading,
};
use khepera_robot::{Command, LedAction, ProtocolError, Reply, Version};
use qlearn::WheelCommand;

#[test]
fn commands_format_as_the_robot_expects() {
    assert_eq!(Command::ReadProximity.encode(), "N\n");
    assert_eq!(Command::Version.encode(), "B\n");
    assert_eq!(Command::ReadPosition.encode(), "H\n");
    assert_eq!(Command::Status.encode(), "K\n");
    assert_eq!(Command::SetPosition([0, -5]).encode(), "G,0,-5\n");
    assert_eq!(
        Command::Led {
            led: 1,
            action: LedAction::Toggle
        }
        .encode(),
        "L,1,2\n"
    );
    assert_eq!(
        Command::set_speeds(WheelCommand::new(10, -3)).encode(),
        "D,10,-3\n"
    );
}

#[test]
fn speeds_are_clamped_to_the_robots_range() {
    assert_eq!(
        Command::set_speeds(WheelCommand::new(500, -500)),
        Command::SetSpeeds(WheelCommand::new(127, -127))
    );
    // Even a hand-built command never leaves the range on the wire.
    assert_eq!(
        Command::SetSpeeds(WheelCommand::new(i16::MAX, i16::MIN)).encode(),
        "D,127,-127\n"
    );
}

#[test]
fn commands_parse_with_any_line_ending() {
    for ending in ["", "\n", "\r", "\r\n"] {
        assert_eq!(
            Command::parse(&format!("D,5,-7{ending}")),
            Ok(Command::SetSpeeds(WheelCommand::new(5, -7)))
        );
        assert_eq!(
            Command::parse(&format!("N{ending}")),
            Ok(Command::ReadProximity)
        );
    }
    assert_eq!(Command::parse("B"), Ok(Command::Version));
    assert_eq!(Command::parse("H"), Ok(Command::ReadPosition));
    assert_eq!(Command::parse("K"), Ok(Command::Status));
    assert_eq!(Command::parse("G,1,2"), Ok(Command::SetPosition([1, 2])));
    assert_eq!(
        Command::parse("L,0,1"),
        Ok(Command::Led {
            led: 0,
            action: LedAction::On
        })
    );
    // The motor controller saturates rather than rejecting large speeds.
    assert_eq!(
        Command::parse("D,900,-900"),
        Ok(Command::SetSpeeds(WheelCommand::new(127, -127)))
    );
}

#[test]
fn bad_commands_are_named() {
    assert!(matches!(
        Command::parse("X"),
        Err(ProtocolError::UnknownCommand(_))
    ));
    assert!(matches!(
        Command::parse("d,1,2"),
        Err(ProtocolError::UnknownCommand(_))
    ));
    assert_eq!(
        Command::parse("D,1"),
        Err(ProtocolError::FieldCount {
            letter: 'D',
            expected: 2,
            got: 1
        })
    );
    assert_eq!(
        Command::parse("N,1"),
        Err(ProtocolError::FieldCount {
            letter: 'N',
            expected: 0,
            got: 1
        })
    );
    assert!(matches!(
        Command::parse("D,a,1"),
        Err(ProtocolError::NotANumber { index: 0, .. })
    ));
    assert!(matches!(
        Command::parse("L,2,1"),
        Err(ProtocolError::OutOfRange { index: 0, .. })
    ));
    assert!(matches!(
        Command::parse("L,0,3"),
        Err(ProtocolError::OutOfRange { index: 1, .. })
    ));
    assert_eq!(Command::parse("\r\n"), Err(ProtocolError::Empty));
}

#[test]
fn replies_round_trip() {
    let replies = [
        (
            Command::Version,
            Reply::Version(Version {
                bios: "5.02".into(),
                protocol: "5.01".into(),
            }),
        ),
        (Command::set_speeds(WheelCommand::STOP), Reply::SpeedsSet),
        (Command::SetPosition([0, 0]), Reply::PositionSet),
        (Command::ReadPosition, Reply::Position([-2_000_000_000, 17])),
        (Command::Status, Reply::Status([1, 1, 0, 1, 1, -3])),
        (
            Command::Led {
                led: 0,
                action: LedAction::Off,
            },
            Reply::LedSet,
        ),
        (
            Command::ReadProximity,
            Reply::Proximity([0, 1, 50, 1023, 7, 300, 999, 12]),
        ),
    ];
    for (command, reply) in replies {
        let line = reply.encode();
        assert!(line.ends_with("\r\n"), "{line:?}");
        assert_eq!(Reply::parse(&command, &line), Ok(reply.clone()), "{line:?}");
    }
    assert_eq!(
        Reply::Proximity([1, 2, 3, 4, 5, 6, 7, 8]).encode(),
        "n,1,2,3,4,5,6,7,8\r\n"
    );
}

#[test]
fn replies_must_echo_the_commands_letter() {
    let e = Reply::parse(&Command::ReadProximity, "d\r\n");
    assert_eq!(
        e,
        Err(ProtocolError::WrongEcho {
            expected: 'n',
            got: "d".into()
        })
    );
    // An upper-case echo is not a reply.
    assert!(matches!(
        Reply::parse(&Command::ReadProximity, "N,1,2,3,4,5,6,7,8"),
        Err(ProtocolError::WrongEcho { .. })
    ));
}

#[test]
fn rejections_are_recognised() {
    for line in [PROTOCOL_ERROR, COMMAND_NOT_FOUND, "Command not found"] {
        assert!(
            matches!(
                Reply::parse(&Command::ReadProximity, line),
                Err(ProtocolError::Rejected { command: 'N', .. })
            ),
            "{line}"
        );
    }
}

#[test]
fn every_value_is_checked() {
    let n = &Command::ReadProximity;
    assert_eq!(
        Reply::parse(n, "n,1,2,3"),
        Err(ProtocolError::FieldCount {
            letter: 'n',
            expected: 8,
            got: 3
        })
    );
    assert_eq!(
        Reply::parse(n, "n,1,2,3,4,5,6,7,8,9"),
        Err(ProtocolError::FieldCount {
            letter: 'n',
            expected: 8,
            got: 9
        })
    );
    assert!(matches!(
        Reply::parse(n, "n,1,2,3,4,5,6,7,1024"),
        Err(ProtocolError::OutOfRange {
            index: 7,
            value: 1024,
            min: 0,
            max: 1023,
            ..
        })
    ));
    assert!(matches!(
        Reply::parse(n, "n,1,2,3,-4,5,6,7,8"),
        Err(ProtocolError::OutOfRange { index: 3, .. })
    ));
    for noise in [
        "n,1,2,3,4x,5,6,7,8",
        "n,1,2,3,,5,6,7,8",
        "n,1,2,3,+4,5,6,7,8",
        "n,1,2,3, 4,5,6,7,8",
    ] {
        assert!(
            matches!(
                Reply::parse(n, noise),
                Err(ProtocolError::NotANumber { index: 3, .. })
            ),
            "{noise}"
        );
    }
    assert!(matches!(
        Reply::parse(n, "n,1,2,3,\u{7f}4,5,6,7,8"),
        Err(ProtocolError::NotAscii(_))
    ));
    assert!(matches!(
        Reply::parse(n, &"n,1".repeat(100)),
        Err(ProtocolError::TooLong(_))
    ));
    assert_eq!(Reply::parse(n, ""), Err(ProtocolError::Empty));
    assert!(matches!(
        Reply::parse(&Command::ReadPosition, "h,1,999999999999"),
        Err(ProtocolError::NotANumber { .. })
    ));
    assert!(matches!(
        Reply::parse(&Command::ReadPosition, "h,1,4294967296"),
        Err(ProtocolError::OutOfRange { .. })
    ));
    assert!(matches!(
        Reply::parse(&Command::Status, "k,1,1,0,1,1"),
        Err(ProtocolError::FieldCount { got: 5, .. })
    ));
    assert!(matches!(
        Reply::parse(&Command::Version, "b,5.02"),
        Err(ProtocolError::FieldCount { got: 1, .. })
    ));
    assert!(matches!(
        Reply::parse(&Command::Version, "b,5.x,5.01"),
        Err(ProtocolError::NotANumber { index: 0, .. })
    ));
    assert!(matches!(
        Reply::parse(&Command::set_speeds(WheelCommand::STOP), "d,0"),
        Err(ProtocolError::FieldCount { .. })
    ));
}

#[test]
fn readings_scale_to_the_unit_interval_and_back() {
    assert_eq!(reading_to_unit(0), 0.0);
    assert_eq!(reading_to_unit(1023), 1.0);
    assert_eq!(reading_to_unit(5000), 1.0);
    assert_eq!(unit_to_reading(0.0), 0);
    assert_eq!(unit_to_reading(1.0), 1023);
    assert_eq!(unit_to_reading(2.0), 1023);
    assert_eq!(unit_to_reading(f32::NAN), 0);
    for raw in [0u16, 1, 511, 512, 1022, 1023] {
        assert_eq!(unit_to_reading(reading_to_unit(raw)), raw);
    }
}
