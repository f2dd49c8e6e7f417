# Sourced by the install tests: serve_from DIR HUDDLE [ARGS...] starts `HUDDLE serve --port 0`
# in DIR, waits for its "Huddle serving" line, asks it for GET / and checks the viewer's page
# comes back, then stops it with SIGINT and checks it exits 0. Uses bash's /dev/tcp, so the test
# needs no HTTP client installed.
serve_from() {
  local dir=$1 huddle=$2
  shift 2
  local out="$dir/serve.out"
  (cd "$dir" && exec "$huddle" serve --port 0 --log-dir "$dir/logs" "$@" >"$out" 2>"$dir/serve.err") &
  local pid=$!
  local url=""
  for _ in $(seq 1 300); do
    url=$(sed -n 's|^Huddle serving \(http://[^ ]*\)$|\1|p' "$out")
    [ -n "$url" ] && break
    kill -0 "$pid" 2>/dev/null || { echo "huddle serve exited early:"; cat "$dir/serve.err"; return 1; }
    sleep 0.1
  done
  [ -n "$url" ] || { echo "huddle serve printed no address"; kill -INT "$pid"; return 1; }
  local hostport=${url#http://}
  hostport=${hostport%/}
  local host=${hostport%:*} port=${hostport##*:}
  exec 3<>"/dev/tcp/$host/$port"
  printf 'GET / HTTP/1.1\r\nHost: %s\r\nConnection: close\r\n\r\n' "$hostport" >&3
  local answer
  answer=$(timeout 10 cat <&3)
  exec 3<&-
  kill -INT "$pid"
  wait "$pid"
  local status=$?
  case "$answer" in
    "HTTP/1.1 200"*"<title>"*) ;;
    *) echo "GET / from $url did not give the viewer's page:"; echo "$answer" | head -5; return 1 ;;
  esac
  [ "$status" = 0 ] || { echo "huddle serve exited $status after SIGINT"; return 1; }
  echo "served the viewer from $dir ($url)"
}
