# Sourced by the results' collect.sh scripts (docs/results/navigation/*/collect.sh).
gather() {  # gather OUT PREFIX PARTS...: concatenate the parts' routes into OUT, if all exist
  local out=$1 prefix=$2; shift 2
  for k in "$@"; do [ -f $prefix-$k/navigation.md ] || return 1; done
  mkdir -p $out; : > $out/routes.jsonl
  for k in "$@"; do cat $prefix-$k/routes.jsonl >> $out/routes.jsonl; cp $prefix-$k/navigation.md $out/navigation-rooms$k.md; done
}
