# Snakemake profile: the main job on a SLURM cluster (needs snakemake-executor-plugin-slurm, a dev requirement).
#
#   snakemake --profile profiles/slurm --config preset=paper seeds=0,1,2 variants=true
#   snakemake --profile profiles/slurm --config preset=paper --dry-run      # list the jobs, submit nothing
#
# Every stage is one SLURM job (one papermill run); Snakemake submits a stage when its inputs are done and keeps
# running on the login node until the last one finishes (run it in tmux/screen). Edit the partition/account names
# for your cluster here, or override them per run: --default-resources slurm_partition=...
executor: slurm
cores: 16                     # the CPTS timing benchmark's threads (threads: workflow.cores), and the cap on any stage's
jobs: 24                      # stages queued or running at once
latency-wait: 60              # seconds to wait for outputs to appear on a shared file system
rerun-incomplete: true        # a stage cut off (time limit, node failure) reruns and resumes from its checkpoints
keep-going: true              # one failed task does not stop the other tasks
printshellcmds: true

default-resources:
  slurm_partition: "cpu"      # your CPU partition
  # slurm_account: "myproject"
  runtime: 240                # minutes (collect, derivation, the results table, the CPTS benchmark)
  mem_mb: 16000
  gpu: 0

# The GPU stages of the paper preset declare `resources: gpu=1` in the Snakefile (locally: --resources gpu=1).
# On SLURM the gpu resource becomes a generic-resource request: gres "gpu:1" on the GPU partition. (gpu is set to 0
# here so that the plugin does not add its own --gpus request on top of --gres.)
set-resources:
  pretrain:
    slurm_partition: "gpu"    # your GPU partition
    gres: "gpu:1"
    gpu: 0
    runtime: 720
    mem_mb: 32000
  task:
    slurm_partition: "gpu"
    gres: "gpu:1"
    gpu: 0
    runtime: 480
    mem_mb: 32000
  variants:
    slurm_partition: "gpu"
    gres: "gpu:1"
    gpu: 0
    runtime: 480
    mem_mb: 32000

# threads per stage (cpus-per-task): the Snakefile's `threads` config value, 8 on the paper preset (--config threads=N)
