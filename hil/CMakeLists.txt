# hil: filled by later issues
