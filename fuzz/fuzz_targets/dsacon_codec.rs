//! The DSACON32 binary codec (`decode_packet`, `PacketDecoder`, the configuration and frame
//! parsers). A packet that decodes re-encodes to exactly the bytes it was decoded from; the
//! streaming decoder finds the same first packet as `decode_packet`; a configuration that
//! parses encodes to a payload that parses back equal.
#![no_main]
use libfuzzer_sys::fuzz_target;
use tactile_hw::dsacon::codec::{
    ControllerConfig, MatrixConfig, Packet, PacketDecoder, SensorConfig, decode_packet,
    parse_configure_acquisition, parse_frame,
};

fuzz_target!(|data: &[u8]| {
    if let Ok(d) = decode_packet(data) {
        let bytes = d.packet.encode().expect("a decoded packet re-encodes");
        assert_eq!(
            &bytes[..],
            &data[d.skipped..d.consumed],
            "re-encoding gives the input bytes"
        );
        let p = &d.packet;
        if let Ok(c) = ControllerConfig::parse(p) {
            // compared as bytes: a float field may be NaN
            let q = Packet {
                id: p.id,
                payload: c.encode(),
            };
            let again = ControllerConfig::parse(&q).expect("an encoded config parses");
            assert_eq!(again.encode(), q.payload);
        }
        if let Ok(c) = SensorConfig::parse(p) {
            // compared as bytes: a float field may be NaN
            let q = Packet {
                id: p.id,
                payload: c.encode(),
            };
            let again = SensorConfig::parse(&q).expect("an encoded config parses");
            assert_eq!(again.encode(), q.payload);
        }
        if let Ok(c) = MatrixConfig::parse(p) {
            // compared as bytes: a float field may be NaN
            let q = Packet {
                id: p.id,
                payload: c.encode(),
            };
            let again = MatrixConfig::parse(&q).expect("an encoded config parses");
            assert_eq!(again.encode(), q.payload);
        }
        let _ = parse_configure_acquisition(&p.payload);
        let cells: Vec<usize> = data.iter().take(3).map(|&b| usize::from(b % 16)).collect();
        let _ = parse_frame(p, &cells);
    }
    // the streaming decoder, fed in two pieces, decodes the same packets as decode_packet
    let mid = data.len() / 2;
    let mut dec = PacketDecoder::default();
    dec.push(&data[..mid]);
    let mut streamed = Vec::new();
    while let Some(r) = dec.next_packet() {
        streamed.push(r);
        if streamed.len() > 1000 {
            break;
        }
    }
    dec.push(&data[mid..]);
    while let Some(r) = dec.next_packet() {
        streamed.push(r);
        if streamed.len() > 2000 {
            break;
        }
    }
    if let Ok(d) = decode_packet(data) {
        let first_ok = streamed.iter().find_map(|r| r.as_ref().ok());
        assert_eq!(
            first_ok,
            Some(&d.packet),
            "streaming finds the first packet"
        );
    }
});
