//! `choreo corpus ...`: building corpora.

use crate::cli::{CorpusArgs, CorpusBuildArgs, CorpusCommand};
use crate::output::{refuse_overwriting_inputs, write_atomically};
use anyhow::Result;

pub fn run(args: &CorpusArgs) -> Result<()> {
    match &args.command {
        CorpusCommand::Build(build_args) => build(build_args),
    }
}

fn build(args: &CorpusBuildArgs) -> Result<()> {
    let corpus = choreo_corpus::load_corpus(&args.folder)?;
    let files = choreo_corpus::bvh_files(&corpus, args.seed)?;
    let inputs = [
        args.folder.join(choreo_corpus::vocabulary::VOCABULARY_FILE),
        args.folder.join(choreo_corpus::vocabulary::PIECES_FILE),
    ];
    let mut seconds = 0.0;
    let mut postures = 0;
    for file in &files {
        let path = args.output.join(&file.file_name);
        refuse_overwriting_inputs(&path, &inputs)?;
        write_atomically(&path, file.text.as_bytes())?;
        seconds += file.duration_s;
        postures += file.postures;
    }
    println!(
        "{}: {} clips, {postures} postures at {} Hz, {seconds:.1} s at {} fps",
        args.output.display(),
        files.len(),
        choreo_corpus::POSTURE_RATE,
        choreo_corpus::FPS
    );
    Ok(())
}
