pub mod foam;
