//! Interruption: what a signal (SIGINT, SIGTERM, SIGHUP) removes of the
//! unfinished output before the process exits.
//!
//! Output in progress is registered: a temporary folder removed as a whole
//! and folders the run created for it, removed if empty, deepest first. The
//! process's signal handling (the command's) calls [`interrupt`], which takes
//! the registry's lock and removes everything registered, then exits.
//!
//! [`hold`] gives a critical section: while it is held, a signal waits, so
//! the moves that put finished output in place are never cut halfway.
//!
//! Abort and out-of-memory kills cannot run any handler: the next command
//! that writes the same folder removes what they left (see
//! [`super::OutputDir`]).

use std::path::PathBuf;
use std::sync::{Mutex, MutexGuard};

/// What to remove when a signal arrives.
#[derive(Debug)]
struct Entry {
    id: u64,
    /// Removed with everything in it.
    tree: PathBuf,
    /// Removed if empty, in order (deepest first).
    empty_dirs: Vec<PathBuf>,
}

#[derive(Debug, Default)]
struct Registry {
    next_id: u64,
    entries: Vec<Entry>,
}

static REGISTRY: Mutex<Registry> = Mutex::new(Registry {
    next_id: 0,
    entries: Vec::new(),
});

fn lock() -> MutexGuard<'static, Registry> {
    // A panic elsewhere while holding the lock leaves the list intact.
    REGISTRY.lock().unwrap_or_else(|e| e.into_inner())
}

/// Keeps its paths registered for removal on a signal until dropped.
#[derive(Debug)]
pub struct Registration {
    id: u64,
}

impl Drop for Registration {
    fn drop(&mut self) {
        lock().entries.retain(|e| e.id != self.id);
    }
}

impl Registry {
    fn register(&mut self, tree: PathBuf, empty_dirs: Vec<PathBuf>) -> Registration {
        let id = self.next_id;
        self.next_id += 1;
        self.entries.push(Entry {
            id,
            tree,
            empty_dirs,
        });
        Registration { id }
    }
}

/// A critical section: signals wait until it is dropped. Create what is to
/// be registered inside one, so no signal falls between its creation and
/// its registration. Do not drop a [`Registration`] while holding it (the
/// lock is not reentrant).
pub struct Hold {
    guard: MutexGuard<'static, Registry>,
}

impl Hold {
    /// Registers `tree` (removed with its content) and `empty_dirs`
    /// (removed if empty, in the order given) for removal should a signal
    /// end the process before the returned registration is dropped.
    pub fn register(&mut self, tree: PathBuf, empty_dirs: Vec<PathBuf>) -> Registration {
        self.guard.register(tree, empty_dirs)
    }
}

/// Enters a critical section (see [`Hold`]).
pub fn hold() -> Hold {
    Hold { guard: lock() }
}

/// Removes `tree` even while other threads still write into it: files they
/// create during the removal make one pass fail, so it is retried.
fn remove_tree(tree: &std::path::Path) {
    for _ in 0..50 {
        match std::fs::remove_dir_all(tree) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                std::thread::sleep(std::time::Duration::from_millis(2));
            }
            _ => return,
        }
    }
}

/// Removes everything registered (the signal thread's work).
fn clean_up(registry: &mut Registry) -> Vec<PathBuf> {
    let mut removed = Vec::new();
    for entry in registry.entries.drain(..) {
        if entry.tree.exists() {
            remove_tree(&entry.tree);
            removed.push(entry.tree.clone());
        }
        for dir in &entry.empty_dirs {
            let _ = std::fs::remove_dir(dir);
        }
    }
    removed
}

/// Everything registered, removed: what a signal handler does before the
/// process exits. The registry stays locked while this is held, so no
/// output is put in place (or registered) meanwhile: hold it until exit.
pub struct Interrupted {
    _guard: MutexGuard<'static, Registry>,
    /// The temporary folders removed.
    pub removed: Vec<PathBuf>,
}

/// Removes everything registered (see [`Interrupted`]); waits for a
/// [`Hold`] to end first.
pub fn interrupt() -> Interrupted {
    let mut guard = lock();
    let removed = clean_up(&mut guard);
    Interrupted {
        _guard: guard,
        removed,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clean_up_removes_registered_trees_and_empty_parents_only() {
        let dir = tempfile::tempdir().unwrap();
        let parent = dir.path().join("a");
        let tree = parent.join(".out.tmp-1-0");
        std::fs::create_dir_all(tree.join("sub")).unwrap();
        std::fs::write(tree.join("sub/f.txt"), b"x").unwrap();
        let kept = dir.path().join("kept");
        std::fs::create_dir(&kept).unwrap();
        std::fs::write(kept.join("user.txt"), b"mine").unwrap();

        let mut registry = Registry::default();
        registry.entries.push(Entry {
            id: 0,
            tree: tree.clone(),
            empty_dirs: vec![parent.clone(), kept.clone()],
        });
        let removed = clean_up(&mut registry);
        assert_eq!(removed, vec![tree]);
        assert!(!parent.exists());
        assert_eq!(std::fs::read(kept.join("user.txt")).unwrap(), b"mine");
        assert!(registry.entries.is_empty());
    }

    #[test]
    fn a_dropped_registration_is_forgotten() {
        let path = PathBuf::from("/nonexistent/registration-test");
        let mut hold = hold();
        let r = hold.register(path.clone(), Vec::new());
        drop(hold);
        assert!(lock().entries.iter().any(|e| e.tree == path));
        drop(r);
        assert!(!lock().entries.iter().any(|e| e.tree == path));
    }
}
