print "tail_end read after the deck"
