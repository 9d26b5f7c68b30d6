"$QUATROT" --print --rotate x:-1e400
