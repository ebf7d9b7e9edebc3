mod cli {}
mod plot;
