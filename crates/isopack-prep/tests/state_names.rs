//! State names: parsed as typed (A' also as Ap, any case), displayed as in
//! the paper, file stems without quotes, lists in the paper's order.

use isopack_prep::State;

#[test]
fn names_round_trip_and_a_prime_has_a_plain_file_stem() {
    for state in State::ALL {
        assert_eq!(state.to_string().parse::<State>(), Ok(state));
        assert_eq!(state.file_stem().parse::<State>(), Ok(state));
        assert!(state.file_stem().chars().all(|c| c.is_ascii_alphanumeric()));
    }
    for name in ["A'", "a'", "Ap", "AP", "ap", " A' "] {
        assert_eq!(name.parse::<State>(), Ok(State::Ap), "{name}");
    }
    assert_eq!(State::Ap.to_string(), "A'");
    assert_eq!(State::Ap.file_stem(), "Ap");
    assert_eq!("z".parse::<State>(), Ok(State::Z));
    for bad in ["", "E", "A''", "Bp"] {
        assert!(bad.parse::<State>().is_err(), "{bad}");
    }
}

#[test]
fn lists_are_in_the_paper_order() {
    let names: Vec<String> = State::ALL.iter().map(State::to_string).collect();
    assert_eq!(names, ["A", "A'", "B", "C", "D", "Z"]);
    assert_eq!(State::TABLE_IV, [State::A, State::B, State::C, State::D]);
}

#[test]
fn each_state_compresses_at_its_pressure_friction_and_cap() {
    // κ of eq. 21 for glass: 10 kPa → 39000, 1 kPa → 181000 (Sec. II A).
    let kappa = |s: State| s.material().kappa();
    for s in [State::A, State::Ap, State::C] {
        assert!((kappa(s) / 39000.0 - 1.0).abs() < 0.01, "{s}: {}", kappa(s));
    }
    for s in [State::B, State::D, State::Z] {
        assert!(
            (kappa(s) / 181000.0 - 1.0).abs() < 0.01,
            "{s}: {}",
            kappa(s)
        );
    }
    let mu = |s: State| s.material().friction().mu();
    assert_eq!(
        State::ALL.map(mu),
        [0.0, 0.0, 0.02, 0.3, 0.3, f64::INFINITY]
    );
    assert_eq!(
        State::ALL.map(State::max_inertia_number),
        [None, None, Some(1e-4), None, Some(1e-3), Some(1e-3)]
    );
    assert!(State::ALL.iter().all(|s| s.material().zeta() == 0.98));
}
