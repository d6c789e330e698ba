//! Logging through the host's callback, by the categories of modelDescription.xml.
//!
//! FMI 2.0's logger is a C variadic function whose message is a printf format, so every
//! message goes out as `"%s"` with the text as its argument: a `%` in a variable value can
//! never be read as a format directive; `#` starts a variable reference in FMI 2.0
//! messages and is doubled. FMI 3.0's logger takes the message as it is.
//!
//! Which categories are on: the status categories (discards and errors) from the
//! start, because the standard expects the logger to have explained every error;
//! `logEvents` and `logAll` only with `loggingOn`. SetDebugLogging changes any of them.

use std::ffi::{c_char, CString};

use fmi_sys::fmi2::{fmi2CallbackLogger, fmi2ComponentEnvironment};
use fmi_sys::fmi3::{fmi3InstanceEnvironment, fmi3LogMessageCallback};

use super::values::LOG_CATEGORIES;
use super::Status;

/// Index of a category in LOG_CATEGORIES.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    Events = 0,
    StatusDiscard = 1,
    StatusError = 2,
    All = 3,
}

const _: () = assert!(LOG_CATEGORIES.len() == 4);

impl Category {
    fn name(self) -> &'static str {
        LOG_CATEGORIES[self as usize].0
    }

    #[inline]
    fn bit(self) -> u8 {
        1 << self as u8
    }

}
const ALL_CATEGORIES: u8 = (1 << 4) - 1;
const STATUS_CATEGORIES: u8 = (1 << Category::StatusDiscard as u8) | (1 << Category::StatusError as u8);

/// Where messages go: the host's callback of one standard.
pub enum Sink {
    Fmi2 { callback: fmi2CallbackLogger, environment: fmi2ComponentEnvironment, instance_name: CString },
    Fmi3 { callback: fmi3LogMessageCallback, environment: fmi3InstanceEnvironment },
}

impl Sink {
    #[inline]
    fn is_some(&self) -> bool {
        match self {
            Sink::Fmi2 { callback, .. } => callback.is_some(),
            Sink::Fmi3 { callback, .. } => callback.is_some(),
        }
    }
}

/// The host's logger with the enabled categories.
pub struct Logger {
    sink: Sink,
    enabled: u8,
}

impl Logger {
    pub fn new(sink: Sink, logging_on: bool) -> Self {
        let mut logger = Logger { sink, enabled: 0 };
        logger.reset(logging_on);
        logger
    }

    /// The categories on at instantiation.
    pub fn reset(&mut self, logging_on: bool) {
        self.enabled = if logging_on { ALL_CATEGORIES } else { STATUS_CATEGORIES };
    }

    /// The mask first: a byte test, all that every call pays while the category is off.
    #[inline]
    pub fn is_enabled(&self, category: Category) -> bool {
        self.enabled & category.bit() != 0 && self.sink.is_some()
    }

    /// fmi2SetDebugLogging: `categories` empty means all of them.
    pub fn set(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        let mut mask = 0u8;
        if categories.is_empty() {
            mask = ALL_CATEGORIES;
        }
        for name in categories {
            match LOG_CATEGORIES.iter().position(|(n, _)| n == name) {
                Some(i) => mask |= 1 << i,
                None => {
                    let known: Vec<&str> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
                    return Err(format!("unknown log category \"{name}\" (declared: {})", known.join(", ")));
                }
            }
        }
        if on {
            self.enabled |= mask;
        } else {
            self.enabled &= !mask;
        }
        Ok(())
    }

    /// Sends `message` under `category` with `status`, if that category is on.
    pub fn log(&self, category: Category, status: Status, message: &str) {
        if !self.is_enabled(category) {
            return;
        }
        let name = CString::new(category.name()).expect("category names have no NUL");
        match &self.sink {
            Sink::Fmi2 { callback: Some(callback), environment, instance_name } => {
                let Ok(text) = CString::new(message.replace('#', "##").replace('\0', " ")) else { return };
                const FORMAT: &[u8] = b"%s\0";
                // SAFETY: the host gave us this logger for exactly these arguments; every
                // string is NUL-terminated and outlives the call, and the format consumes
                // one string argument.
                unsafe {
                    callback(
                        *environment,
                        instance_name.as_ptr(),
                        status as _,
                        name.as_ptr(),
                        FORMAT.as_ptr() as *const c_char,
                        text.as_ptr(),
                    );
                }
            }
            Sink::Fmi3 { callback: Some(callback), environment } => {
                let Ok(text) = CString::new(message.replace('\0', " ")) else { return };
                // SAFETY: as above, for FMI 3.0's logger (no format string).
                unsafe { callback(*environment, status as _, name.as_ptr(), text.as_ptr()) };
            }
            _ => {}
        }
    }

    /// Logs an event (mode switches, initialisation) with status OK.
    pub fn event(&self, message: &str) {
        if self.is_enabled(Category::Events) {
            self.log(Category::Events, Status::Ok, message);
        }
    }
}
