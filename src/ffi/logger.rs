//! Passing messages to the master's logger callback, by log category.
//!
//! Messages are queued while a call runs and handed to the callback only after the call is done
//! with the instance ([`Outbox`]): a master that calls the FMU from inside its logger (allowed
//! by nothing, done by some) then meets an instance that no other call is using.

use std::cell::{Cell, RefCell};
use std::ffi::{CString, c_char};

use fmi_sys::fmi2::{
    fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status, fmi2Status_fmi2Error,
    fmi2Status_fmi2Fatal, fmi2Status_fmi2OK,
};
use fmi_sys::fmi3::{fmi3InstanceEnvironment, fmi3LogMessageCallback};

use crate::interface::variables::LOG_CATEGORIES;

pub const EVENTS: &str = "logEvents";
/// EVENTS' place in [`LOG_CATEGORIES`], so that the per-step check compares no strings.
const EVENTS_INDEX: usize = 0;
const _: () = assert!(LOG_CATEGORIES[EVENTS_INDEX].0.len() == EVENTS.len());
pub const ERROR: &str = "logStatusError";
pub const FATAL: &str = "logStatusFatal";

/// The master's logger, in the shape of the FMI version it was handed over in.
#[derive(Clone)]
pub enum Callback {
    /// FMI 2.0: printf-like, with the instance name.
    Fmi2 {
        logger: fmi2CallbackLogger,
        environment: fmi2ComponentEnvironment,
        instance_name: CString,
    },
    /// FMI 3.0: the message as it is.
    Fmi3 {
        logger: fmi3LogMessageCallback,
        environment: fmi3InstanceEnvironment,
    },
}

impl Callback {
    fn is_some(&self) -> bool {
        match self {
            Self::Fmi2 { logger, .. } => logger.is_some(),
            Self::Fmi3 { logger, .. } => logger.is_some(),
        }
    }

    fn send(&self, message: &Message) {
        let category = c_string(message.category);
        let text = c_string(&message.text);
        match self {
            Self::Fmi2 {
                logger: Some(logger),
                environment,
                instance_name,
            } => {
                const FORMAT: &[u8] = b"%s\0";
                // SAFETY: the master gave this callback for this purpose; the format is "%s"
                // with one NUL-terminated string argument, so a '%' in the message is never
                // interpreted.
                unsafe {
                    logger(
                        *environment,
                        instance_name.as_ptr(),
                        message.status,
                        category.as_ptr(),
                        FORMAT.as_ptr() as *const c_char,
                        text.as_ptr(),
                    );
                }
            }
            Self::Fmi3 {
                logger: Some(logger),
                environment,
            } => {
                // SAFETY: the master gave this callback for this purpose; both strings are
                // NUL-terminated and outlive the call.
                unsafe {
                    logger(
                        *environment,
                        message.status,
                        category.as_ptr(),
                        text.as_ptr(),
                    )
                };
            }
            _ => {}
        }
    }
}

pub struct Logger {
    callback: Callback,
    /// Whether the master gave a callback at all: asked on every step, so a plain flag.
    has_callback: bool,
    /// One switch per entry of [`LOG_CATEGORIES`].
    enabled: [bool; LOG_CATEGORIES.len()],
    /// Messages of the call in progress, not yet handed to the master.
    pending: RefCell<Vec<Message>>,
    /// Whether `pending` has any: asked after every call, so a plain flag.
    queued: Cell<bool>,
}

struct Message {
    status: fmi2Status,
    category: &'static str,
    text: String,
}

/// The messages of a finished call with what it takes to deliver them: owned copies, so that
/// the instance may even be freed by the callback.
pub struct Outbox {
    callback: Callback,
    messages: Vec<Message>,
}

impl Outbox {
    pub fn deliver(self) {
        for message in &self.messages {
            self.callback.send(message);
        }
    }
}

/// A C string from any text: interior NULs become spaces so nothing is cut or lost.
pub fn c_string(text: &str) -> CString {
    CString::new(text.replace('\0', " ")).unwrap_or_default()
}

fn category_index(name: &str) -> Option<usize> {
    LOG_CATEGORIES.iter().position(|(n, _)| *n == name)
}

impl Logger {
    /// With logging off only the status categories are on: errors are always worth reporting.
    pub fn new(callback: Callback, logging_on: bool) -> Self {
        let mut enabled = [true; LOG_CATEGORIES.len()];
        if !logging_on {
            for (switch, (name, _)) in enabled.iter_mut().zip(LOG_CATEGORIES) {
                *switch = *name != EVENTS;
            }
        }
        Self {
            has_callback: callback.is_some(),
            callback,
            enabled,
            pending: RefCell::new(Vec::new()),
            queued: Cell::new(false),
        }
    }

    /// Whether step events are logged: asked on every fmi2DoStep, so by index.
    pub fn events_enabled(&self) -> bool {
        self.has_callback && self.enabled[EVENTS_INDEX]
    }

    pub fn is_enabled(&self, category: &str) -> bool {
        self.has_callback && category_index(category).is_some_and(|i| self.enabled[i])
    }

    /// `fmi2SetDebugLogging`: no names means every category; an unknown name changes nothing.
    pub fn set_categories(&mut self, on: bool, names: &[String]) -> Result<(), String> {
        if names.is_empty() {
            self.enabled = [on; LOG_CATEGORIES.len()];
            return Ok(());
        }
        let indices = names
            .iter()
            .map(|n| category_index(n).ok_or_else(|| format!("unknown log category \"{n}\"")))
            .collect::<Result<Vec<_>, _>>()?;
        for i in indices {
            self.enabled[i] = on;
        }
        Ok(())
    }

    /// Queues a message for the master if its category is on.
    pub fn log(&self, status: fmi2Status, category: &'static str, message: &str) {
        if !self.is_enabled(category) {
            return;
        }
        self.pending.borrow_mut().push(Message {
            status,
            category,
            text: message.to_string(),
        });
        self.queued.set(true);
    }

    /// Whether messages wait to be delivered.
    #[inline]
    pub fn has_queued(&self) -> bool {
        self.queued.get()
    }

    /// The queued messages, to deliver once the call is done with the instance; `None` (and
    /// no allocation) when there are none.
    #[inline]
    pub fn outbox(&self) -> Option<Outbox> {
        // Asked after every call: most have nothing to say, so only the flag is inline.
        if self.queued.replace(false) {
            self.take_outbox()
        } else {
            None
        }
    }

    #[cold]
    #[inline(never)]
    fn take_outbox(&self) -> Option<Outbox> {
        let messages = std::mem::take(&mut *self.pending.borrow_mut());
        (!messages.is_empty()).then(|| Outbox {
            callback: self.callback.clone(),
            messages,
        })
    }

    pub fn event(&self, message: &str) {
        self.log(fmi2Status_fmi2OK, EVENTS, message);
    }

    pub fn error(&self, message: &str) {
        self.log(fmi2Status_fmi2Error, ERROR, message);
    }

    pub fn fatal(&self, message: &str) {
        self.log(fmi2Status_fmi2Fatal, FATAL, message);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn events_index_names_the_events_category() {
        assert_eq!(category_index(EVENTS), Some(EVENTS_INDEX));
    }
}
