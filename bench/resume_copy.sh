# resume_copy.sh: sourced by the bench scripts. copy_for_resume SRC DEST makes DEST a fresh copy
# of the run folder SRC to resume from: its files (CSVs, case, summary; not its snapshot
# folders) and its newest checkpoint only, so that every timed run starts from the same state.
copy_for_resume() {
  local src=$1 dest=$2 checkpoint
  checkpoint=$(ls "$src"/checkpoint_*.h5 | sort | tail -n 1)
  rm -rf "$dest"
  mkdir -p "$dest"
  find "$src" -maxdepth 1 -type f ! -name 'checkpoint_*' -exec cp {} "$dest"/ \;
  cp "$checkpoint" "$dest"/
}
