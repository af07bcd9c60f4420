# Command-line programs installed with vkc.
