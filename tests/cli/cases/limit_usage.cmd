# A limit that does not exist, a value that is not a whole number in the
# limit's range, and a bad QUATROT_MAX_ value are usage errors (exit 2),
# before any input is read.
"$QUATROT" --limit size=1 -r x:90 nothere.obj; echo "name $?"
"$QUATROT" --limit input -r x:90 nothere.obj; echo "no value $?"
"$QUATROT" --limit input=1.5M -r x:90 nothere.obj; echo "fraction $?"
"$QUATROT" --limit obj-statement=1M -r x:90 nothere.obj; echo "below $?"
"$QUATROT" --limit json-depth=2k -r x:90 nothere.obj; echo "above $?"
QUATROT_MAX_BUFFER=lots "$QUATROT" -r x:90 nothere.obj; echo "env $?"
QUATROT_MAX_BUFFER= "$QUATROT" --limit buffer=1G -r x:90 nothere.obj; echo "empty env $?"
exit 0
