# Step timing shared by the job scripts (sourced, not run):
#   step "what"        announces a step on stderr
#   done_step "name"   records the wall time since the previous step
#   timing_report      prints every step's time and the total
#   total_s            the wall time since this file was sourced, s
timings=()
t_start=$(date +%s.%N)
t_step=$t_start
step() { printf '\n==> %s\n' "$*" >&2; }
done_step() {
    local now; now=$(date +%s.%N)
    timings+=("$(printf '%-34s %7.1f s' "$1" "$(echo "$now - $t_step" | bc)")")
    t_step=$now
}
total_s() { echo "$(date +%s.%N) - $t_start" | bc; }
timing_report() {
    printf '%s\n' "${timings[@]}"
    printf '%-34s %7.1f s\n' "total" "$(total_s)"
}
