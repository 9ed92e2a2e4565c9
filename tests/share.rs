//! URL-hash state decoding (app::share) under arbitrary input.

use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    /// URL-hash state: arbitrary text, and `s=` with arbitrary (valid base64) bytes, give a
    /// scenario or a message.
    #[test]
    fn url_hash_never_panics(
        text in "[ -~]{0,300}",
        bytes in prop::collection::vec(any::<u8>(), 0..300),
    ) {
        use base64::Engine as _;
        let _ = gearwear::app::share::decode(&text);
        let h = format!("v=1&s={}", base64::engine::general_purpose::URL_SAFE_NO_PAD.encode(&bytes));
        match gearwear::app::share::decode(&h) {
            Ok(Some((Some(s), _))) => {
                let _ = gearwear_core::validate(&s);
            }
            Ok(_) => {}
            Err(e) => prop_assert!(!e.is_empty()),
        }
    }
}
