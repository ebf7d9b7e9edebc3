//! A bounded keyed store: the oldest entry goes when a new one would exceed the bound.

use std::collections::{HashMap, VecDeque};

#[derive(Debug)]
pub struct Store<T: Clone> {
    capacity: usize,
    entries: HashMap<String, T>,
    order: VecDeque<String>,
}

impl<T: Clone> Store<T> {
    pub fn new(capacity: usize) -> Store<T> {
        Store {
            capacity: capacity.max(1),
            entries: HashMap::new(),
            order: VecDeque::new(),
        }
    }

    pub fn get(&self, key: &str) -> Option<T> {
        self.entries.get(key).cloned()
    }

    pub fn insert(&mut self, key: String, value: T) {
        if self.entries.insert(key.clone(), value).is_none() {
            self.order.push_back(key);
        }
        while self.order.len() > self.capacity {
            if let Some(oldest) = self.order.pop_front() {
                self.entries.remove(&oldest);
            }
        }
    }

    pub fn len(&self) -> usize {
        self.entries.len()
    }

    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_oldest_entry_goes_first_and_the_bound_holds() {
        let mut store = Store::new(2);
        store.insert("a".into(), 1);
        store.insert("b".into(), 2);
        store.insert("c".into(), 3);
        assert_eq!(store.len(), 2);
        assert_eq!(store.get("a"), None);
        assert_eq!(store.get("b"), Some(2));
        assert_eq!(store.get("c"), Some(3));
    }
}
