//! The settings in eframe's storage (localStorage on the web), as JSON. Apart from
//! `settings.rs` so that file stays free of eframe (the fuzz crate compiles it on its own).

use crate::settings::Settings;

impl Settings {
    /// The settings kept in eframe's storage (localStorage on the web), if there are any that
    /// parse. JSON rather than eframe's RON helpers: the web build has no RON (Cargo.toml).
    /// Settings stored as RON by an older build do not parse and give way to the defaults once.
    pub fn load(storage: &dyn eframe::Storage) -> Option<Self> {
        let text = storage.get_string(eframe::APP_KEY)?;
        match serde_json::from_str(&text) {
            Ok(settings) => Some(settings),
            Err(err) => {
                log::warn!("stored settings ignored: {err}");
                None
            }
        }
    }

    /// Writes the settings to eframe's storage, as JSON.
    pub fn store(&self, storage: &mut dyn eframe::Storage) {
        match serde_json::to_string(self) {
            Ok(text) => storage.set_string(eframe::APP_KEY, text),
            Err(err) => log::warn!("settings not stored: {err}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use eframe::Storage as _;

    use super::*;
    use crate::memory_storage::MemoryStorage;
    use h4_core::ControllerKind;

    #[test]
    fn stored_settings_load_back() {
        let mut storage = MemoryStorage::default();
        assert_eq!(Settings::load(&storage), None);
        let settings = Settings {
            controller: ControllerKind::PdFeedForward,
            cycle_time_s: 0.49,
            looping: false,
            ..Settings::default()
        };
        settings.store(&mut storage);
        assert_eq!(Settings::load(&storage), Some(settings));
    }

    #[test]
    fn unreadable_storage_gives_no_settings() {
        let mut storage = MemoryStorage::default();
        // What eframe's RON helpers wrote before the settings were stored as JSON.
        storage.set_string(
            eframe::APP_KEY,
            "(mode: Kinematic, looping: false)".to_owned(),
        );
        assert_eq!(Settings::load(&storage), None);
    }
}
