//! Unit tests of the fuzz campaign: the checkpoint format and the case specs.

use super::*;

#[test]
fn checkpoint_round_trips_and_rejects_nonsense() {
    let mut cp = Checkpoint::new(Ident {
        seed: 77,
        shard: Shard { k: 2, m: 5 },
        cases: 1000,
        top: TopKind::Datapath,
    });
    cp.done = 12;
    cp.failures = 1;
    cp.solves = 11;
    cp.worst_ratio = 0.125;
    cp.cases_csv_bytes = 999;
    cp.elapsed_s = 1.5;
    cp.counts.insert(("well_spread".into(), "solved".into()), 7);
    let p = Path::new("ck");
    let back = Checkpoint::parse(p, &cp.to_text()).expect("parses");
    assert_eq!(back, cp);
    let broken = cp.to_text().replace("done = 12", "done = twelve");
    let e = Checkpoint::parse(p, &broken).expect_err("bad number");
    assert!(e.to_string().contains("done"), "{e}");
    let too_many = cp.to_text().replace("done = 12", "done = 1000");
    assert!(Checkpoint::parse(p, &too_many).is_err());
    let no_seed = cp.to_text().replace("seed = 77\n", "");
    let e = Checkpoint::parse(p, &no_seed).expect_err("missing");
    assert!(e.to_string().contains("missing `seed`"), "{e}");
}

#[test]
fn case_specs_depend_only_on_seed_and_index() {
    let a = CaseSpec::new(5, 17);
    let b = CaseSpec::new(5, 17);
    assert_eq!(
        (a.seed, a.family, a.build_n, a.full_w),
        (b.seed, b.family, b.build_n, b.full_w)
    );
    assert_ne!(CaseSpec::new(6, 17).seed, a.seed);
    // the CSV of a case reads back to the problem that runs, with the
    // row count that names its build and the W the spec asks for
    let mut full = 0;
    for i in 0..64 {
        let s = CaseSpec::new(5, i);
        let p = prepare(&s).expect("prepares");
        assert_eq!(p.sample.w_full, s.full_w.is_some(), "{i}: W");
        full += usize::from(s.full_w.is_some());
        let want = if s.build_n == 6 { 6..=6 } else { 7..=8 };
        assert!(
            want.contains(&p.rows),
            "{i}: {} rows on N = {}",
            p.rows,
            s.build_n
        );
        let again = prepare(&s).expect("prepares");
        assert_eq!(p.csv, again.csv);
    }
    // one case in four, give or take (64 cases: 16 expected)
    assert!((8..=24).contains(&full), "{full} of 64 with a full W");
}
