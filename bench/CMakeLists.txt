# Benchmarks are scripts and ember subcommands (bench/*.sh, ember bench dem|cfd); nothing to build here.
