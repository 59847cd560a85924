//! Unit tests of the pause streams, the monitor's rules and the response
//! codes (no model needed).

use super::config::Stream;
use super::*;

fn ok_sample() -> Sample {
    Sample {
        aresetn: true,
        ..Sample::default()
    }
}

#[test]
fn streams_are_independent_and_reproducible() {
    let mut a = Stream::new(7, 0);
    let mut b = Stream::new(7, 1);
    let mut a2 = Stream::new(7, 0);
    let xs: Vec<u64> = (0..8).map(|_| a.next()).collect();
    let ys: Vec<u64> = (0..8).map(|_| b.next()).collect();
    let zs: Vec<u64> = (0..8).map(|_| a2.next()).collect();
    assert_ne!(xs, ys);
    assert_eq!(xs, zs);
    let mut s = Stream::new(1, 2);
    let n = (0..10_000).filter(|_| s.go(30)).count();
    assert!((6_500..7_500).contains(&n), "{n}");
}

#[test]
fn monitor_flags_each_rule() {
    // B without a request
    let mut m = Monitor::new();
    let s = Sample {
        bvalid: true,
        ..ok_sample()
    };
    assert!(matches!(
        m.sample(&s, 3),
        Err(AxiError::Protocol {
            cycle: 3,
            rule: Rule::BWithoutRequest,
            ..
        })
    ));
    // R without a request
    let mut m = Monitor::new();
    let s = Sample {
        rvalid: true,
        ..ok_sample()
    };
    assert!(matches!(
        m.sample(&s, 0),
        Err(AxiError::Protocol {
            rule: Rule::RWithoutRequest,
            ..
        })
    ));
    // AW dropped before READY
    let mut m = Monitor::new();
    let s = Sample {
        awvalid: true,
        awaddr: 0x10,
        ..ok_sample()
    };
    m.sample(&s, 0).expect("first");
    assert!(matches!(
        m.sample(&ok_sample(), 1),
        Err(AxiError::Protocol {
            rule: Rule::AwHeld,
            ..
        })
    ));
    // R data changed under backpressure, then EXOKAY
    let mut m = Monitor::new();
    let s = Sample {
        arvalid: true,
        arready: true,
        ..ok_sample()
    };
    m.sample(&s, 0).expect("ar");
    let r1 = Sample {
        rvalid: true,
        rdata: 1,
        ..ok_sample()
    };
    m.sample(&r1, 1).expect("r1");
    let r2 = Sample { rdata: 2, ..r1 };
    assert!(matches!(
        m.sample(&r2, 2),
        Err(AxiError::Protocol {
            rule: Rule::RHeld,
            ..
        })
    ));
    let mut m = Monitor::new();
    m.sample(&s, 0).expect("ar");
    let ex = Sample { rresp: 1, ..r1 };
    assert!(matches!(
        m.sample(&ex, 1),
        Err(AxiError::Protocol {
            rule: Rule::ExOkay,
            ..
        })
    ));
    // valids right after reset
    let mut m = Monitor::new();
    m.sample(&Sample::default(), 0).expect("reset cycle");
    let s = Sample {
        bvalid: true,
        ..ok_sample()
    };
    assert!(matches!(
        m.sample(&s, 1),
        Err(AxiError::Protocol {
            rule: Rule::ValidAfterReset,
            ..
        })
    ));
    // master valid during reset
    let mut m = Monitor::new();
    let s = Sample {
        arvalid: true,
        ..Sample::default()
    };
    assert!(matches!(
        m.sample(&s, 0),
        Err(AxiError::Protocol {
            rule: Rule::MasterValidInReset,
            ..
        })
    ));
    // unbalanced counts
    let mut m = Monitor::new();
    let s = Sample {
        awvalid: true,
        awready: true,
        ..ok_sample()
    };
    m.sample(&s, 0).expect("aw");
    assert!(matches!(
        m.check_balanced(1),
        Err(AxiError::Protocol {
            rule: Rule::CountMismatch,
            ..
        })
    ));
}

#[test]
fn resp_codes_round_trip() {
    for b in 0..4u64 {
        assert_eq!(u64::from(Resp::from_bits(b).bits()), b);
    }
    assert_eq!(Resp::SlvErr.to_string(), "SLVERR (0b10)");
}
